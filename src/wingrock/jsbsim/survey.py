"""Every aircraft of the jsbsim package through the import: what each carries that a wing-rock analysis needs
(rolling and yawing moments that depend on sideslip and on the angle of attack up to high angles, damping in
roll and yaw, a side force) and what it lacks; one that cannot be imported gets the import's one line.

``python -m wingrock.jsbsim.survey`` prints the table of docs/jsbsim-aircraft.md (a test keeps the two equal).
"""

from __future__ import annotations

import math
import sys
import tempfile

from wingrock.errors import InputError
from wingrock.jsbsim import catalog, openloop, xml_model

__all__ = ["HIGH_ALPHA_DEG", "survey_row", "survey", "markdown"]

#: Angle of attack (deg) up to which the lateral tables must reach to count as high-alpha data.
HIGH_ALPHA_DEG = 30.0
#: Angle-of-attack properties (to deg); the wing's angle of attack counts, as it moves with alpha.
_ALPHA = {
    "aero/alpha-rad": 180.0 / math.pi,
    "aero/alpha-deg": 1.0,
    "aero/alpha-wing-rad": 180.0 / math.pi,
    "aero/alpha-wing-deg": 1.0,
}
_BETA = {"aero/beta-rad", "aero/beta-deg", "aero/mag-beta-rad", "aero/mag-beta-deg"}


def _tables(node):
    if node[0] == "table":
        yield node[1]
    elif node[0] in ("op", "unary"):
        for child in node[2]:
            yield from _tables(child)


def _axis_facts(aero: xml_model.AeroModel, axes) -> dict:
    """What the functions of the given axes read (following the file's own functions) and how far in alpha
    their tables reach (deg)."""
    reads, alpha_max, seen = set(), -math.inf, set()
    todo = [n for a in axes for n in aero.forces.get(a, []) + aero.moments.get(a, [])]
    while todo:
        name = todo.pop()
        if name in seen or name not in aero.functions:
            continue
        seen.add(name)
        f = aero.functions[name]
        props = f.properties()
        reads |= props
        todo += [p for p in props if p in aero.functions]
        for table in _tables(f.node):
            for var, keys in zip(table.variables, (table.rows, table.columns, table.breakpoints)):
                if var in _ALPHA and keys is not None:
                    alpha_max = max(alpha_max, float(keys[-1]) * _ALPHA[var])
    return {"reads": reads, "alpha_max_deg": alpha_max}


def survey_row(name: str) -> dict:
    """One aircraft of the package: the import's facts, or its one-line error."""
    path = catalog.package_root() / "aircraft" / name / f"{name}.xml"
    row = {"aircraft": name}
    try:
        aero = xml_model.read_aero(path)
    except InputError as err:
        return {**row, "imports": False, "error": str(err).replace(str(path), f"{name}.xml")}
    row["imports"] = True
    row["title"] = aero.name
    lateral = _axis_facts(aero, ("ROLL", "YAW", "L", "N"))
    side = _axis_facts(aero, ("SIDE", "Y"))
    lift = _axis_facts(aero, ("LIFT", "Z", "NORMAL"))
    reads = lateral["reads"]
    row["lift_of_alpha"] = bool(lift["reads"] & set(_ALPHA))
    row["lateral_of_beta"] = bool(reads & _BETA)
    row["lateral_of_alpha"] = bool(reads & set(_ALPHA))
    row["roll_yaw_damping"] = {"velocities/p-aero-rad_sec", "velocities/r-aero-rad_sec"} <= reads or {
        "velocities/p-rad_sec",
        "velocities/r-rad_sec",
    } <= reads
    row["side_force"] = bool(side["reads"] & _BETA)
    row["lateral_alpha_max_deg"] = lateral["alpha_max_deg"] if math.isfinite(lateral["alpha_max_deg"]) else None
    with tempfile.TemporaryDirectory() as tmp:
        try:
            openloop.write_open_loop(path, tmp, aero)
            row["open_loop"] = "yes"
        except InputError as err:
            row["open_loop"] = str(err).replace(str(path), f"{name}.xml")
    row["fixed_wing"] = row["lift_of_alpha"] and bool(aero.moments.get("ROLL") or aero.moments.get("L"))
    lacks = []
    if not row["lateral_of_beta"]:
        lacks.append("no rolling or yawing moment in sideslip")
    if not row["lateral_of_alpha"]:
        lacks.append("lateral moments independent of alpha")
    elif (row["lateral_alpha_max_deg"] or -math.inf) < HIGH_ALPHA_DEG:
        lacks.append(f"lateral tables end below {HIGH_ALPHA_DEG:g} deg")
    if not row["roll_yaw_damping"]:
        lacks.append("no roll and yaw damping")
    if not row["side_force"]:
        lacks.append("no side force in sideslip")
    if row["open_loop"] != "yes":
        lacks.append("no open-loop variant")
    row["lacks"] = lacks
    row["analysable"] = row["fixed_wing"] and not lacks
    return row


def survey() -> list[dict]:
    """:func:`survey_row` of every aircraft of the package."""
    return [survey_row(n) for n in catalog.aircraft_names()]


def markdown(rows: list[dict]) -> str:
    """The table of docs/jsbsim-aircraft.md."""
    head = (
        "| aircraft | lift in alpha, rolling moment | lateral moments of beta and alpha | lateral tables reach (deg) | roll and yaw "
        "damping | side force | open loop | for the analysis |\n|---|---|---|---|---|---|---|---|"
    )
    out = [head]
    for r in rows:
        if not r["imports"]:
            out.append(f"| {r['aircraft']} | - | - | - | - | - | - | cannot be imported: {r['error']} |")
            continue
        yes = {True: "yes", False: "no"}
        reach = "-" if r["lateral_alpha_max_deg"] is None else f"{r['lateral_alpha_max_deg']:.0f}"
        both = yes[r["lateral_of_beta"] and r["lateral_of_alpha"]]
        verdict = (
            "carries what it needs"
            if r["analysable"]
            else (
                "no lift that depends on alpha, or no rolling moment" if not r["fixed_wing"] else "; ".join(r["lacks"])
            )
        )
        ol = "yes" if r["open_loop"] == "yes" else "no"
        out.append(
            f"| {r['aircraft']} | {yes[r['fixed_wing']]} | {both} | {reach} | {yes[r['roll_yaw_damping']]} | "
            f"{yes[r['side_force']]} | {ol} | {verdict} |"
        )
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    sys.stdout.write(markdown(survey()))
