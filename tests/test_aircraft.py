"""The appendix data file: parsing both readings and every validation error on a bad file."""

import re
from pathlib import Path

import pytest
import sympy as sp

from wingrock import aircraft

DATA = Path(__file__).resolve().parents[1] / "data" / "generic_fighter.txt"
TEXT = DATA.read_text(encoding="utf-8")


def test_readings_share_terms_and_differ_where_the_note_says():
    r1, r2 = aircraft.parse(DATA, "R1"), aircraft.parse(DATA, "R2")
    a0, beta, betadot, p, alpha = sp.symbols("a0 beta betadot p alpha")
    syms = {s: sp.Symbol(s) for s in aircraft.SYMBOLS}
    cl1, cl2 = r1.moment_expr("C_l", syms), r2.moment_expr("C_l", syms)
    # R1: Cl_p = -0.40 + 0.63 a0 + 0.79 a0^2 - 0.975 a0^3 (appendix-reading.md, linear consequences)
    assert sp.expand(cl1.diff(p).subs({beta: 0, alpha: 0, sp.Symbol("r"): 0})) == sp.expand(
        sp.Rational("-0.40") + sp.Rational("0.63") * a0 + sp.Rational("0.79") * a0**2 - sp.Rational("0.975") * a0**3
        - sp.Rational("0.006") * 3 * p**2)
    # R2 moves the bracket onto betadot, all plus
    assert cl2.diff(betadot).subs(a0, 1) == sp.Rational("-0.22") + sp.Rational("0.63") + sp.Rational("0.79") \
        + sp.Rational("0.975") - sp.Rational("0.08") - sp.Rational("0.01")
    assert r1.moment_expr("C_m", syms) == r2.moment_expr("C_m", syms)
    cn_diff = sp.expand(r1.moment_expr("C_n", syms) - r2.moment_expr("C_n", syms))
    assert cn_diff == sp.expand(sp.Rational("-0.19") * (a0 - alpha) * beta)


def test_default_reading_is_the_first_declared():
    assert aircraft.parse(DATA).reading == "R1"


def test_every_garbled_term_carries_raw_glyphs():
    ac = aircraft.parse(DATA, "R1")
    for terms in ac.moments.values():
        for t in terms:
            assert t.raw, f"line {t.line} has no raw OCR glyphs"


def _bad(tmp_path, old, new, count=1):
    assert old in TEXT, old
    path = tmp_path / "bad.txt"
    path.write_text(TEXT.replace(old, new, count), encoding="utf-8")
    return path


def _line_of(text):
    return next(i for i, line in enumerate(TEXT.splitlines(), 1) if text in line)


@pytest.mark.parametrize("old, new, message", [
    ("0.4            beta^3", "0.4            gamma^3", "unknown symbol 'gamma'"),
    ("0.4            beta^3", "0.4x           beta^3", "coefficient '0.4x' is not a number"),
    ("0.4            beta^3", "0.4            beta^2", "symmetry violation: C_l must be odd"),
    ("0.26           beta^2", "0.26           beta^3", "symmetry violation: C_m must be even"),
    ("-0.3           r   ", "-0.3           r^2 ", "symmetry violation: C_n must be odd"),
    ("Iyy = 162700 kg m^2", "Iyy = -162700 kg m^2", "Iyy = -162700 must be positive"),
    ("Ixz = 6780 kg m^2", "Ixz = 90000 kg m^2", "is not positive definite"),
    ("V = 100 m/s", "V = 100 km/h", "unit 'km/h'"),
    ("b = 12 m", "b = twelve m", "b 'twelve' is not a number"),
    ("0.05           r                  -    *", "0.05           r                  -    R3", "reading 'R3' is not declared"),
    ("1.6            alpha*beta", "1.6            alpha*beta^x", "power 'x'"),
])
def test_bad_value_names_file_line_and_value(tmp_path, old, new, message):
    path = _bad(tmp_path, old, new)
    line = _line_of(old.split("   ")[0] if "=" in old else old)
    with pytest.raises(aircraft.AircraftDataError, match=re.escape(message)) as err:
        aircraft.parse(path, "R1")
    assert str(err.value).startswith(f"{path}:{line}:"), str(err.value)


def test_missing_field_is_named(tmp_path):
    path = _bad(tmp_path, "rho = 1.225 kg/m^3\n", "")
    with pytest.raises(aircraft.AircraftDataError, match=r"missing field 'rho' in section \[flight\]"):
        aircraft.parse(path)


def test_unknown_reading_is_named():
    with pytest.raises(aircraft.AircraftDataError, match="unknown reading 'R9'"):
        aircraft.parse(DATA, "R9")


def test_unknown_section_and_malformed_term(tmp_path):
    with pytest.raises(aircraft.AircraftDataError, match=r"unknown section \[C_x\]"):
        aircraft.parse(_bad(tmp_path, "[C_n]", "[C_x]"))
    with pytest.raises(aircraft.AircraftDataError, match="a term needs"):
        aircraft.parse(_bad(tmp_path, '-0.3           r                  -    *         "— 0.3r"', "-0.3 r"))
