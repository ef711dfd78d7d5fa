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
      start_deg: {$ref: "#/$defs/angle_or_auto"}
      stop_deg: {$ref: "#/$defs/angle_or_auto"}
      points: {type: integer, minimum: 2, maximum: 100001}
    required: [start_deg, stop_deg, points]
  figure_angles:
    type: object
    additionalProperties: false
    properties:
      stable_deg: {$ref: "#/$defs/figure_angle"}
      unstable_deg: {$ref: "#/$defs/figure_angle"}
      limit_cycle_deg: {$ref: "#/$defs/figure_angle"}
    required: [stable_deg, unstable_deg, limit_cycle_deg]
  cases_deg:
    type: array
    items: {$ref: "#/$defs/angle"}
    uniqueItems: true
  simulation:
    type: object
    additionalProperties: false
    properties:
      t_end_s: {type: number, minimum: 50, maximum: 100000}
      rtol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-6}
      atol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-6}
      dt_s: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      window_s: {type: number, minimum: 5}
      store_every: {type: integer, minimum: 1}
      initial_attitude:   # the bounds of wingrock.inputs.aircraft.RANGES for the [stated] initial attitude
        oneOf:
          - const: stated
          - type: object
            additionalProperties: false
            properties:
              beta: {type: number, minimum: -1.5, maximum: 1.5}
              phi: {type: number, minimum: -1.5, maximum: 1.5}
              theta: {type: number, minimum: -1.5, maximum: 1.5}
            required: [beta, phi, theta]
    required: [t_end_s, rtol, atol, dt_s, window_s, store_every, initial_attitude]
  continuation:
    type: object
    additionalProperties: false
    properties:
      orbit_range_deg:
        oneOf:
          - const: auto
          - {type: array, items: {$ref: "#/$defs/angle"}, minItems: 2, maxItems: 2}
      orbit_dsmax: {type: number, exclusiveMinimum: 0, maximum: 1}
      timeout_s: {type: number, minimum: 10}
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 1}
      sweep_deg:
        oneOf:
          - const: auto
          - {type: array, items: {$ref: "#/$defs/angle"}, uniqueItems: true}
    required: [orbit_range_deg, orbit_dsmax, timeout_s, tolerance, sweep_deg]
  theory:
    type: object
    additionalProperties: false
    properties:
      branch_points: {type: integer, minimum: 2, maximum: 10000}
    required: [branch_points]
  study:
    type: object
    additionalProperties: false
    properties:
      limit_cycle_deg: {$ref: "#/$defs/angle_or_auto"}
      map:
        type: object
        additionalProperties: false
        properties:
          parameter: {type: string, minLength: 1}
          half_width: {type: number, exclusiveMinimum: 0, maximum: 10}
          points: {type: integer, minimum: 3, maximum: 10001}
          alpha0_points: {type: integer, minimum: 2, maximum: 10001}
          chunk_points: {type: integer, minimum: 1}
          auto_check: {type: boolean}
        required: [parameter, half_width, points, alpha0_points, chunk_points, auto_check]
      uncertainty:
        type: object
        additionalProperties: false
        properties:
          samples: {type: integer, minimum: 8, maximum: 1048576}
          seed: {type: integer, minimum: 0}
          chunk_rows: {type: integer, minimum: 1}
          parameters:
            type: object
            additionalProperties: {type: string}
        required: [samples, seed, chunk_rows, parameters]
    required: [limit_cycle_deg, map, uncertainty]
  ensemble:
    type: object
    additionalProperties: false
    properties:
      onset_tolerance_deg: {type: number, exclusiveMinimum: 0, maximum: 20}
      onset_deg: {$ref: "#/$defs/angle_or_stated"}
      stable_deg: {$ref: "#/$defs/angle_or_stated"}
      wing_rock_deg: {$ref: "#/$defs/angle_or_stated"}
      amplitudes_deg: {$ref: "#/$defs/angle_or_stated"}
      chunk_classes: {type: integer, minimum: 1}
      member_chunks: {type: integer, minimum: 1, maximum: 1000}
    required: [onset_tolerance_deg, onset_deg, stable_deg, wing_rock_deg, amplitudes_deg, chunk_classes, member_chunks]
  jsbsim:
    type: object
    additionalProperties: false
    properties:
      aircraft: {type: string, minLength: 1}
      altitude_ft: {type: number, minimum: 0, maximum: 80000}
      alpha0_deg:
        type: object
        additionalProperties: false
        properties:
          start: {$ref: "#/$defs/angle"}
          stop: {$ref: "#/$defs/angle"}
          step: {type: number, exclusiveMinimum: 0, maximum: 20}
        required: [start, stop, step]
      reference_deg: {$ref: "#/$defs/angle_or_auto"}
      speed_scan_fps:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 2
      simulate_deg:
        type: array
        items: {$ref: "#/$defs/angle"}
      sweep_angles_deg:
        oneOf:
          - const: auto
          - type: object
            additionalProperties: false
            properties:
              start: {$ref: "#/$defs/angle"}
              stop: {$ref: "#/$defs/angle"}
              step: {type: number, exclusiveMinimum: 0, maximum: 20}
            required: [start, stop, step]
      simulation:
        type: object
        additionalProperties: false
        properties:
          t_end_s: {type: number, exclusiveMinimum: 0, maximum: 100000}
          beta0_deg: {type: number, exclusiveMinimum: 0, maximum: 30}
          window_s: {type: number, exclusiveMinimum: 0}
        required: [t_end_s, beta0_deg, window_s]
    required: [aircraft, altitude_ft, alpha0_deg, reference_deg, speed_scan_fps, simulate_deg, sweep_angles_deg, simulation]
required: [aircraft, reading, readings, kinematics, alpha0_grid, figure_angles, cases_deg, simulation, continuation,
           theory, study, ensemble, jsbsim]
$defs:
  angle: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90}   # as wingrock.inputs.aircraft.RANGES for angles
  angle_or_stated:
    oneOf:
      - const: stated
      - {$ref: "#/$defs/angle"}
  angle_or_auto:
    oneOf:
      - const: auto
      - {$ref: "#/$defs/angle"}
  figure_angle:
    oneOf:
      - enum: [stated, auto]
      - {$ref: "#/$defs/angle"}
