$schema: "https://json-schema.org/draft/2020-12/schema"
description: wingrock pipeline configuration
type: object
additionalProperties: false
properties:
  aircraft:
    type: string
    description: path of the aircraft data file
  reading:
    type: string
    pattern: "^[A-Za-z0-9_]+$"
  readings:
    type: array
    items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
    minItems: 1
    uniqueItems: true
  kinematics:
    enum: [exact, eq2]
  alpha0_grid:
    type: object
    additionalProperties: false
    properties:
      start_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90}
      stop_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90}
      points: {type: integer, minimum: 2, maximum: 100001}
    required: [start_deg, stop_deg, points]
  cases_deg:
    type: array
    items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90}
    minItems: 1
    uniqueItems: true
required: [aircraft, reading, readings, kinematics, alpha0_grid, cases_deg]
