"""The paper's onset of wing rock (Sec. IV: alpha0 = 29.23 deg) from the data file alone, and the inertia
constants the equations of motion are built on, against their textbook closed forms.

The onset is the Hopf point of the Dutch roll: the alpha0 where the real part of its eigenvalue crosses zero
from below. It is computed two ways that share no inertia algebra: from the parametric model's linear part
(:mod:`wingrock.model.parametric`, which builds its own inertia matrix from the file's numbers) and from the
Jacobian of the sympy full model (:func:`wingrock.model.eom.full_model`, built on
:meth:`wingrock.model.eom.Constants.of`). Neither needs Eq. 8, the MTS engine or a pipeline build.
"""

import math

import numpy as np
import pytest
import sympy as sp

from wingrock.inputs import aircraft
from wingrock.model import eom, linear, parametric, regime

DATA = "data/generic_fighter.txt"
#: Sec. IV: "the onset of wing rock (mu = 0) in this case is alpha0 = 29.23 deg".
PAPER_ONSET_DEG = 29.23
#: The stated onset is printed to 0.01 deg, so the true value of the paper's root lies within 0.005 deg of it.
#: The paper's onset is the root of its mu, which equals 2 Re(lambda_DR) only to the order of its expansion
#: (small damping): the root of mu and the eigenvalue crossing differ by about 0.01 deg for this aircraft
#: (the summary's check mu_vs_eigenvalue), a difference the paper could not resolve at two decimals. 0.005 +
#: 0.015 deg holds both; it is under half the report's verdict tolerance and tight enough to tell the readings
#: of the garbled terms apart (the onset of the next-ranked reading R2 lies 0.03 deg from the stated one).
ONSET_TOL_DEG = 0.02
#: The two computations of the same eigenvalue crossing agree to their root-finding tolerance.
ROUTES_TOL_DEG = 1e-7


@pytest.fixture(scope="module")
def ac():
    return aircraft.parse(DATA, "R1")


@pytest.fixture(scope="module")
def full(ac):
    return eom.full_model(ac)


def _parametric_onset(ac):
    """The first up crossing of Re(lambda_DR) in the validity range from the order-1 parametric model."""
    found = parametric.onsets(parametric.ParametricModel.derive(ac, order=1)).crossings
    return regime.first_up(found)


def _full_model_onset(ac, full):
    """The same crossing from the Jacobian of the full model at the trim (lateral block beta, phi, p, r)."""
    J = sp.lambdify(eom.a0, full.jacobian(eom.Y).subs({s: 0 for s in eom.Y}), "numpy")
    index = [eom.Y.index(s) for s in (eom.beta, eom.phi, eom.p, eom.r)]
    lateral = np.ix_(index, index)

    def real(a_deg):
        return linear.dutch_roll(np.linalg.eigvals(np.asarray(J(math.radians(a_deg)), dtype=float)[lateral])).real

    return linear.first_crossing(real, ac.validity["alpha0_min"], ac.validity["alpha0_max"], "Re(Dutch roll)")


def test_the_data_file_states_the_papers_onset(ac):
    """The [stated] section carries the paper's number unchanged (the report's verdict compares with it)."""
    assert ac.stated["onset_deg"] == PAPER_ONSET_DEG


def test_the_onset_from_the_data_file_is_the_papers(ac, full):
    """Both routes find the Dutch roll's Hopf point within ONSET_TOL_DEG of the stated onset and of the paper's,
    and agree with each other to the root finder's tolerance (an inertia term of one of them wrong, e.g. the sign
    of Ixz, moves its onset by most of a degree)."""
    a = _parametric_onset(ac)
    b = _full_model_onset(ac, full)
    assert b == pytest.approx(a, abs=ROUTES_TOL_DEG)
    for onset in (a, b):
        assert abs(onset - ac.stated["onset_deg"]) <= ONSET_TOL_DEG, onset
        assert abs(onset - PAPER_ONSET_DEG) <= ONSET_TOL_DEG, onset


def test_constants_are_the_files_numbers_and_the_textbook_products(ac):
    """Constants.of: the inertias as printed (Ixz with its sign), qbar S b and qbar S c with qbar = rho V^2 / 2,
    b/2V, c/2V and g/V, exact rationals of the printed decimals."""
    k = eom.Constants.of(ac)

    def R(name):
        return sp.Rational(repr(float(ac.scalar(name))))

    assert (k.Ixx, k.Iyy, k.Izz, k.Ixz) == (R("Ixx"), R("Iyy"), R("Izz"), R("Ixz"))
    assert k.Ixz != 0 and k.Ixx * k.Izz - k.Ixz**2 > 0
    qbar = R("rho") * R("V") ** 2 / 2
    assert k.qSb == qbar * R("S") * R("b") and k.qSc == qbar * R("S") * R("c")
    assert (k.b2V, k.c2V, k.gV) == (R("b") / (2 * R("V")), R("c") / (2 * R("V")), R("g") / R("V"))


def test_full_model_rates_are_the_textbook_euler_equations(ac, full):
    """p', q', r' of the full model against the textbook form of Euler's equations with a product of inertia
    (Stevens & Lewis, Aircraft Control and Simulation, Eq. 1.5-4), with Gamma = Ixx Izz - Ixz^2:

        p' = (c1 r + c2 p) q + c3 L + c4 N,   q' = c5 p r - c6 (p^2 - r^2) + c7 M,   r' = (c8 p - c2 r) q + c4 L + c9 N

    the inertias taken from the data file directly and the moments (L, M, N) from the model's own aerodynamics,
    at a few states and angles away from the trim (so that every gyroscopic and cross-coupling term counts)."""
    Ixx, Iyy, Izz, Ixz = (ac.scalar(n) for n in ("Ixx", "Iyy", "Izz", "Ixz"))
    G = Ixx * Izz - Ixz**2
    c = {
        1: ((Iyy - Izz) * Izz - Ixz**2) / G,
        2: (Ixx - Iyy + Izz) * Ixz / G,
        3: Izz / G,
        4: Ixz / G,
        5: (Izz - Ixx) / Iyy,
        6: Ixz / Iyy,
        7: 1 / Iyy,
        8: (Ixx * (Ixx - Iyy) + Ixz**2) / G,
        9: Ixx / G,
    }
    k = eom.Constants.of(ac)
    moments = eom.moments(
        ac, k, eom.p, eom.q, eom.r, eom.theta, eom.q, eom.beta, eom.sideslip_rate(k, eom.p, eom.r, eom.phi)
    )
    f = sp.lambdify((eom.a0, *eom.Y), [*full[3:], *moments], "math")
    rng = np.random.default_rng(3)
    for a0 in (25.0, 29.23, 34.0):
        for y in rng.uniform(-0.3, 0.3, (4, 6)):
            pd, qd, rd, L, M, N = f(math.radians(a0), *y)
            p, q, r = y[3:]
            assert pd == pytest.approx((c[1] * r + c[2] * p) * q + c[3] * L + c[4] * N, rel=1e-10, abs=1e-12)
            assert qd == pytest.approx(c[5] * p * r - c[6] * (p**2 - r**2) + c[7] * M, rel=1e-10, abs=1e-12)
            assert rd == pytest.approx((c[8] * p - c[2] * r) * q + c[4] * L + c[9] * N, rel=1e-10, abs=1e-12)
