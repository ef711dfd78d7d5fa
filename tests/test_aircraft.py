"""The appendix data file: both readings, the [stated] section, truncation, editor variants, bad values.

The bad-value cases themselves are the data-file rows of the corpus in tests/bad_inputs.py.
"""

import random
import re
from pathlib import Path

import pytest
import sympy as sp
from bad_inputs import CASES, TEXT

from wingrock.inputs import aircraft

DATA = Path(__file__).resolve().parents[1] / "data" / "generic_fighter.txt"
CLEAN = aircraft.parse(DATA, "R1")
DATA_CASES = [c for c in CASES if c.data is not None and c.parsed]


def test_readings_share_terms_and_differ_where_the_note_says():
    r1, r2 = aircraft.parse(DATA, "R1"), aircraft.parse(DATA, "R2")
    a0, beta, betadot, p, alpha = sp.symbols("a0 beta betadot p alpha")
    syms = {s: sp.Symbol(s) for s in aircraft.SYMBOLS}
    cl1, cl2 = r1.moment_expr("C_l", syms), r2.moment_expr("C_l", syms)
    # R1: Cl_p = -0.40 + 0.63 a0 + 0.79 a0^2 - 0.975 a0^3 (docs/readings.md, "The four kinds of evidence")
    assert sp.expand(cl1.diff(p).subs({beta: 0, alpha: 0, sp.Symbol("r"): 0})) == sp.expand(
        sp.Rational("-0.40")
        + sp.Rational("0.63") * a0
        + sp.Rational("0.79") * a0**2
        - sp.Rational("0.975") * a0**3
        - sp.Rational("0.006") * 3 * p**2
    )
    # R2 moves the bracket onto betadot, all plus
    assert cl2.diff(betadot).subs(a0, 1) == sp.Rational("-0.22") + sp.Rational("0.63") + sp.Rational(
        "0.79"
    ) + sp.Rational("0.975") - sp.Rational("0.08") - sp.Rational("0.01")
    assert r1.moment_expr("C_m", syms) == r2.moment_expr("C_m", syms)
    cn_diff = sp.expand(r1.moment_expr("C_n", syms) - r2.moment_expr("C_n", syms))
    assert cn_diff == sp.expand(sp.Rational("-0.19") * (a0 - alpha) * beta)


def test_default_reading_is_the_first_declared():
    assert aircraft.parse(DATA).reading == "R1"


def test_every_garbled_term_carries_raw_glyphs():
    for terms in CLEAN.moments.values():
        for t in terms:
            assert t.raw, f"line {t.line} has no raw OCR glyphs"


def test_unknown_reading_is_named():
    with pytest.raises(aircraft.AircraftDataError, match=re.escape("unknown reading (declared: R1, R2) ('R9')")):
        aircraft.parse(DATA, "R9")


def test_stated_section_holds_the_papers_statements():
    assert CLEAN.stated == {
        "onset_deg": 29.23,
        "stable_deg": 29.1,
        "wing_rock_deg": 29.4,
        "limit_cycle_deg": 31.0,
        "initial_beta": 0.058,
        "initial_phi": 0.1,
        "initial_theta": 0.03,
    }
    assert aircraft.Aircraft.from_dict(CLEAN.to_dict()) == CLEAN


def _section(text, name):
    """``text`` without the [name] section (its header, comments and fields up to the next blank line)."""
    start = text.index(f"\n[{name}]\n")
    return text[:start] + text[text.index("\n\n", start + 1) :]


def test_stated_section_and_each_field_are_optional(tmp_path):
    path = tmp_path / "own.txt"
    path.write_text(_section(TEXT, "stated"), encoding="utf-8")
    own = aircraft.parse(path)
    assert own.stated == {} and aircraft.Aircraft.from_dict(own.to_dict()).stated == {}
    no_attitude = re.sub(r"initial_\w+ = .*\n", "", TEXT)
    path.write_text(no_attitude.replace("stable_deg = 29.1 deg", "# no stable angle"), encoding="utf-8")
    assert set(aircraft.parse(path).stated) == {"onset_deg", "wing_rock_deg", "limit_cycle_deg"}
    old = {k: v for k, v in CLEAN.to_dict().items() if k != "stated"}  # a JSON without the stated key
    assert aircraft.Aircraft.from_dict(old).stated == {}


@pytest.mark.parametrize("case", DATA_CASES, ids=[c.id for c in DATA_CASES])
def test_bad_data_file_names_file_line_and_value(tmp_path, case):
    path = tmp_path / "bad.txt"
    path.write_text(case.data(TEXT), encoding="utf-8")
    with pytest.raises(aircraft.AircraftDataError) as err:
        aircraft.parse(path, "R1")
    assert str(err.value) == case.message.replace("{data}", str(path))


def _cut_offsets():
    """Every line end after the header, and a sample of byte offsets, of the shipped file."""
    data = TEXT.encode("utf-8")
    header = data.index(b"\n[aircraft]")
    ends = [i + 1 for i in range(header, len(data) - 1) if data[i] == ord("\n")]
    sample = random.Random(10).sample(range(header, len(data) - len(b"[end]\n")), 150)
    return sorted(set(ends + sample))


def test_a_file_cut_anywhere_fails_at_the_line_where_it_ends(tmp_path):
    data = TEXT.encode("utf-8")
    path = tmp_path / "cut.txt"
    for offset in _cut_offsets():
        path.write_bytes(data[:offset])
        lines = data[:offset].decode("utf-8", "replace").split("\n")
        last = len(lines) - (lines[-1] == "")
        with pytest.raises(aircraft.AircraftDataError) as err:
            aircraft.parse(path)
        assert str(err.value).startswith(f"{path}:{last}: "), (offset, str(err.value))


@pytest.mark.parametrize("variant", ["crlf", "trailing_spaces", "tabs", "comments_anywhere", "bom", "all"])
def test_text_an_editor_may_produce_parses_the_same(tmp_path, variant):
    edits = {
        "crlf": lambda t: t.replace("\n", "\r\n"),
        "trailing_spaces": lambda t: t.replace("\n", "   \n"),
        "tabs": lambda t: re.sub(r"(?<=\S)  +(?=\S)", "\t", t).replace(" = ", "\t=\t"),
        "comments_anywhere": lambda t: "# first line\n" + t.replace("\n", "\n   # a comment\n\t# another\n"),
        "bom": lambda t: "\ufeff" + t,
    }
    text = TEXT
    for name, edit in edits.items():
        if variant in (name, "all"):
            text = edit(text)
    path = tmp_path / "edited.txt"
    path.write_bytes(text.encode("utf-8"))
    assert _content(aircraft.parse(path, "R1")) == _content(CLEAN)


def _content(ac):
    """What a parse yields, less where it was read from (the file name; term and uncertainty lines move with
    comments)."""
    out = {**ac.to_dict(), "source": None}
    out["moments"] = {m: [{**t, "line": None} for t in terms] for m, terms in out["moments"].items()}
    out["uncertainty"] = {n: {**u, "line": None} for n, u in out["uncertainty"].items()}
    return out


def test_a_file_that_is_not_utf8_names_the_line(tmp_path):
    path = tmp_path / "latin1.txt"
    path.write_bytes(TEXT.replace("generic fighter (", "générique (").encode("latin-1", "replace"))
    with pytest.raises(aircraft.AircraftDataError) as err:
        aircraft.parse(path)
    assert str(err.value).startswith(f"{path}:{TEXT.splitlines().index('[aircraft]') + 2}: not UTF-8 text (byte 0x")


def test_a_file_of_comments_only_says_so(tmp_path):
    path = tmp_path / "comments.txt"
    path.write_text(TEXT[: TEXT.index("[aircraft]")], encoding="utf-8")
    with pytest.raises(aircraft.AircraftDataError, match="the file has only comments, no data"):
        aircraft.parse(path)


def test_declared_uncertainties_belong_to_the_readings_that_have_the_number():
    # the worked example declares 10 % on the five roll-damping terms of C_l in R1; R2 reads four of them as
    # betadot terms (L4, L5), so only C_l:p[L3] is uncertain there
    r1, r2 = (aircraft.parse(DATA, r) for r in ("R1", "R2"))
    assert sorted(r1.uncertainty) == sorted(
        ["C_l:p[L3]", "C_l:p[L4]", "C_l:a0*p[L5]", "C_l:a0^2*p[L5]", "C_l:a0^3*p[L5]"]
    )
    assert list(r2.uncertainty) == ["C_l:p[L3]"]
    assert {k: v for k, v in r1.uncertainty["C_l:p[L4]"].items() if k != "line"} == {
        "kind": "relative",
        "amount": 0.1,
        "distribution": "normal",
    }
    assert set(r1.uncertainty) <= set(r1.numbers())


@pytest.mark.parametrize(
    "text, expected",
    [
        ("10 % normal", {"kind": "relative", "amount": 0.1, "distribution": "normal"}),
        ("0.02 uniform", {"kind": "absolute", "amount": 0.02, "distribution": "uniform"}),
    ],
)
def test_an_uncertainty_is_relative_with_a_percent_sign_and_absolute_without(text, expected):
    assert aircraft.parse_uncertainty(text) == expected


def test_every_number_has_one_name_and_garbled_terms_keep_theirs_across_readings():
    r1, r2 = (aircraft.parse(DATA, r) for r in ("R1", "R2"))
    for ac in (r1, r2):
        names = list(ac.numbers())
        assert len(names) == len(set(names)) == len(aircraft.MODEL_SCALARS) + sum(map(len, ac.moments.values()))
    # the two roll-damping terms of one monomial (L3, L4) are told apart by their reading ids
    assert r1.numbers()["C_l:p[L3]"] == -0.18 and r1.numbers()["C_l:p[L4]"] == -0.22
    assert r2.numbers()["C_l:p[L3]"] == -0.18 and "C_l:p[L4]" not in r2.numbers()
