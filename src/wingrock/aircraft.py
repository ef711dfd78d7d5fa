"""Aircraft data: the paper's Appendix (inertias, geometry, flight condition, C_l, C_m, C_n).

The data file is plain text that a person can check against the paper line by line
(``data/generic_fighter.txt`` documents the format in its header). Each polynomial term carries
the OCR glyphs it was read from and, when the OCR garbled it, a reading id; a line belongs to
every reading (``*``) or to a list of readings, so one file holds R1, R2, ... side by side.

:func:`parse` reads a file for one reading and validates it; every error names the file, the
line and the offending value.
"""

from __future__ import annotations

import json
import os
import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path

import sympy as sp

#: Symbols a monomial may use (the rates are non-dimensional: p b/2V, q c/2V, ...).
SYMBOLS = ("a0", "alpha", "alphadot", "beta", "betadot", "p", "q", "r")
#: Variables whose effect on the spanwise angle of attack is antisymmetric (paper, after Eq. 6).
LATERAL = ("beta", "betadot", "p", "r")
#: Required parity of each moment in the lateral variables: C_l, C_n odd, C_m even.
MOMENT_PARITY = {"C_l": 1, "C_m": 0, "C_n": 1}

#: Scalar fields: section -> {name: unit}.
SCALARS = {
    "inertia": {"Ixx": "kg m^2", "Iyy": "kg m^2", "Izz": "kg m^2", "Ixz": "kg m^2"},
    "geometry": {"b": "m", "c": "m", "S": "m^2"},
    "flight": {"rho": "kg/m^3", "V": "m/s", "g": "m/s^2"},
    "validity": {"alpha0_min": "deg", "alpha0_max": "deg"},
}
_TEXT_SECTIONS = ("aircraft", "readings")
_FACTOR = re.compile(r"^([A-Za-z_][A-Za-z_0-9]*)(?:\^(.+))?$")


class AircraftDataError(ValueError):
    """A data file that cannot be used; the message names file, line and value."""

    def __init__(self, path, line, message):
        where = f"{path}:{line}" if line else f"{path}"
        super().__init__(f"{where}: {message}")
        self.path, self.line = str(path), line


@dataclass
class Term:
    """One term ``coefficient * monomial`` of a moment polynomial."""

    coefficient: float
    powers: dict[str, int]
    monomial: str
    id: str
    raw: str
    line: int

    def lateral_degree(self) -> int:
        return sum(self.powers.get(s, 0) for s in LATERAL)


@dataclass
class Aircraft:
    """Parsed and validated aircraft data for one reading."""

    source: str
    reading: str
    name: str
    readings: dict[str, str]
    inertia: dict[str, float]
    geometry: dict[str, float]
    flight: dict[str, float]
    validity: dict[str, float]
    moments: dict[str, list[Term]] = field(default_factory=dict)

    def to_dict(self) -> dict:
        out = {k: getattr(self, k) for k in
               ("source", "reading", "name", "readings", "inertia", "geometry", "flight", "validity")}
        out["moments"] = {
            m: [{"coefficient": t.coefficient, "monomial": t.monomial, "powers": t.powers,
                 "id": t.id, "raw": t.raw, "line": t.line} for t in terms]
            for m, terms in self.moments.items()}
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "Aircraft":
        moments = {m: [Term(t["coefficient"], dict(t["powers"]), t["monomial"], t["id"], t["raw"],
                            t["line"]) for t in terms] for m, terms in d["moments"].items()}
        return cls(d["source"], d["reading"], d["name"], d["readings"], d["inertia"], d["geometry"],
                   d["flight"], d["validity"], moments)

    def moment_expr(self, moment: str, symbols: dict[str, sp.Symbol] | None = None) -> sp.Expr:
        """The polynomial ``moment`` (C_l, C_m or C_n) as an exact sympy expression.

        Coefficients become exact rationals (``0.975`` -> ``39/40``), so the derived equations of
        motion are exact expressions in alpha0.
        """
        syms = symbols or {s: sp.Symbol(s) for s in SYMBOLS}
        return sp.Add(*[sp.Rational(repr(t.coefficient)) * sp.Mul(*[syms[s] ** k for s, k in t.powers.items()])
                        for t in self.moments[moment]])


def _number(text, path, line, what):
    try:
        value = float(text)
    except ValueError:
        raise AircraftDataError(path, line, f"{what} {text!r} is not a number") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise AircraftDataError(path, line, f"{what} {text!r} is not a finite number")
    return value


def _monomial(text, path, line):
    """Parse ``a0^3*beta`` into {'a0': 3, 'beta': 1}; ``1`` is the empty monomial."""
    if text == "1":
        return {}
    powers: dict[str, int] = {}
    for factor in text.split("*"):
        m = _FACTOR.match(factor)
        if not m:
            raise AircraftDataError(path, line, f"cannot read factor {factor!r} of monomial {text!r}")
        name, power = m.group(1), m.group(2) or "1"
        if name not in SYMBOLS:
            raise AircraftDataError(
                path, line, f"unknown symbol {name!r} in monomial {text!r} (known: {', '.join(SYMBOLS)})")
        if not power.isdigit() or int(power) < 1:
            raise AircraftDataError(path, line, f"power {power!r} of {name!r} in {text!r} is not a positive integer")
        powers[name] = powers.get(name, 0) + int(power)
    return powers


def _split_scalar(body, path, line):
    name, _, rest = body.partition("=")
    name, rest = name.strip(), rest.strip()
    if not name or not rest:
        raise AircraftDataError(path, line, f"expected 'name = value', got {body!r}")
    return name, rest


def parse(path: str | os.PathLike, reading: str | None = None) -> Aircraft:
    """Read and validate an aircraft data file for one reading (default: the first declared).

    Raises :class:`AircraftDataError` naming file, line and value for: a malformed line, an unknown
    section, field or symbol, a non-numeric value or coefficient, a wrong unit, a missing field, a
    term of the wrong parity (C_l, C_n must be odd and C_m even in beta, betadot, p, r), an undeclared
    or unknown reading, a non-positive inertia or Ixx*Izz <= Ixz^2.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as err:
        raise AircraftDataError(path, 0, f"cannot read the file ({err.strerror})") from None
    texts: dict[str, dict[str, str]] = {s: {} for s in _TEXT_SECTIONS}
    scalars: dict[str, dict[str, float]] = {s: {} for s in SCALARS}
    seen_at: dict[tuple[str, str], int] = {}
    raw_terms: dict[str, list[tuple[int, list[str]]]] = {m: [] for m in MOMENT_PARITY}
    section = None
    for n, full in enumerate(lines, start=1):
        body = _strip_comment(full).strip()
        if not body:
            continue
        if body.startswith("["):
            if not body.endswith("]"):
                raise AircraftDataError(path, n, f"malformed section header {body!r}")
            section = body[1:-1].strip()
            if section not in texts and section not in scalars and section not in raw_terms:
                known = ", ".join((*_TEXT_SECTIONS, *SCALARS, *MOMENT_PARITY))
                raise AircraftDataError(path, n, f"unknown section [{section}] (known: {known})")
            continue
        if section is None:
            raise AircraftDataError(path, n, f"line {body!r} is outside any [section]")
        if section in raw_terms:
            try:
                fields = shlex.split(body, comments=False, posix=True)
            except ValueError as err:
                raise AircraftDataError(path, n, f"cannot split term line ({err}): {body!r}") from None
            if len(fields) not in (4, 5):
                raise AircraftDataError(
                    path, n, f"a term needs 'coefficient monomial id readings [\"raw\"]', got {body!r}")
            raw_terms[section].append((n, fields))
            continue
        name, value = _split_scalar(body, path, n)
        if (section, name) in seen_at:
            raise AircraftDataError(path, n, f"{name!r} given twice (first on line {seen_at[section, name]})")
        seen_at[section, name] = n
        if section in texts:
            texts[section][name] = value
            continue
        if name not in SCALARS[section]:
            raise AircraftDataError(
                path, n, f"unknown field {name!r} in [{section}] (known: {', '.join(SCALARS[section])})")
        number, _, unit = value.partition(" ")
        unit = unit.strip()
        scalars[section][name] = _number(number, path, n, name)
        expected = SCALARS[section][name]
        if unit != expected:
            raise AircraftDataError(path, n, f"{name} has unit {unit!r}; expected {expected!r}")

    for sec, names in SCALARS.items():
        for name in names:
            if name not in scalars[sec]:
                raise AircraftDataError(path, 0, f"missing field {name!r} in section [{sec}]")
    if "name" not in texts["aircraft"]:
        raise AircraftDataError(path, 0, "missing field 'name' in section [aircraft]")
    readings = texts["readings"]
    if not readings:
        raise AircraftDataError(path, 0, "no reading declared in section [readings]")
    reading = reading or next(iter(readings))
    if reading not in readings:
        raise AircraftDataError(path, 0, f"unknown reading {reading!r} (declared: {', '.join(readings)})")

    moments: dict[str, list[Term]] = {}
    for moment, rows in raw_terms.items():
        if not rows:
            raise AircraftDataError(path, 0, f"missing section [{moment}] (or it has no terms)")
        moments[moment] = []
        for n, fields in rows:
            coef, mono, tid, tags = fields[:4]
            raw = fields[4] if len(fields) == 5 else ""
            value = _number(coef, path, n, "coefficient")
            powers = _monomial(mono, path, n)
            members = list(readings) if tags == "*" else tags.split(",")
            for tag in members:
                if tag not in readings:
                    raise AircraftDataError(
                        path, n, f"reading {tag!r} is not declared in [readings] ({', '.join(readings)})")
            term = Term(value, powers, mono, tid, raw, n)
            if term.lateral_degree() % 2 != MOMENT_PARITY[moment]:
                kind = "odd" if MOMENT_PARITY[moment] else "even"
                raise AircraftDataError(
                    path, n, f"symmetry violation: {moment} must be {kind} in (beta, betadot, p, r), "
                             f"but term {coef} {mono} has lateral degree {term.lateral_degree()}")
            if reading in members:
                moments[moment].append(term)

    inertia = scalars["inertia"]
    line_of = {name: seen_at["inertia", name] for name in inertia}
    for name in ("Ixx", "Iyy", "Izz"):
        if inertia[name] <= 0:
            raise AircraftDataError(path, line_of[name], f"{name} = {inertia[name]:g} must be positive")
    if inertia["Ixx"] * inertia["Izz"] <= inertia["Ixz"] ** 2:
        raise AircraftDataError(
            path, line_of["Ixz"], f"Ixx*Izz = {inertia['Ixx'] * inertia['Izz']:g} <= Ixz^2 = "
                                  f"{inertia['Ixz'] ** 2:g}: the inertia tensor is not positive definite")
    for sec in ("geometry", "flight"):
        for name, value in scalars[sec].items():
            if value <= 0:
                raise AircraftDataError(path, seen_at[sec, name], f"{name} = {value:g} must be positive")
    lo, hi = scalars["validity"]["alpha0_min"], scalars["validity"]["alpha0_max"]
    if not 0 < lo < hi < 90:
        raise AircraftDataError(path, seen_at["validity", "alpha0_max"],
                                f"validity range [{lo:g}, {hi:g}] deg must satisfy 0 < min < max < 90")
    return Aircraft(str(path), reading, texts["aircraft"]["name"], dict(readings), scalars["inertia"],
                    scalars["geometry"], scalars["flight"], scalars["validity"], moments)


def _strip_comment(line: str) -> str:
    """Drop a '#' comment that is not inside a double-quoted raw-glyph field."""
    inside = False
    for i, ch in enumerate(line):
        if ch == '"':
            inside = not inside
        elif ch == "#" and not inside:
            return line[:i]
    return line


def load(path: str | os.PathLike) -> Aircraft:
    """Load the JSON written by the ``parse_appendix`` rule."""
    return Aircraft.from_dict(json.loads(Path(path).read_text(encoding="utf-8")))
