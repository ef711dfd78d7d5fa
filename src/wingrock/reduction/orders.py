"""The orders of the theory beyond the paper, their keys and their labels, without imports.

:mod:`wingrock.theory.higher_order` computes them (and re-exports these names); the outputs
(:mod:`wingrock.outputs.figures`, :mod:`wingrock.outputs.report`) label them from here, so that drawing a
figure or writing a report does not import the reduction (sympy).
"""

from __future__ import annotations

__all__ = ["ORDERS", "BEST", "RESUMMATION", "TOLERANCES", "pade_degrees", "LABELS", "NAMES"]

#: Orders of the theory summarised by :func:`wingrock.theory.higher_order.theory_summary` (the paper's MTS is
#: "paper"): summary key -> order.
ORDERS = {
    "third_order": 3,
    "fifth_order": 5,
    "seventh_order": 7,
    "ninth_order": 9,
    "eleventh_order": 11,
    "thirteenth_order": 13,
    "fifteenth_order": 15,
}
#: The order of the default predictions (summary ``analytic_best_order``): the highest.
BEST = "fifteenth_order"
#: The resummation tabulated beside the orders: key -> the order whose amplitude equation it resums.
RESUMMATION = {"pade": 15}
#: Relative amplitude tolerances of the accuracy ranges: key -> tolerance.
TOLERANCES = {"within_1pct_deg": 0.01, "within_3pct_deg": 0.03, "within_5pct_deg": 0.05}


def pade_degrees(order: int) -> tuple[int, int]:
    """(L, M) of the Pade approximant [L/M] in u = A^2 of the amplitude equation of ``order``: its K = (order - 1)/2
    coefficients of u^1..u^K give L = ceil(K/2), M = floor(K/2) (:func:`wingrock.theory.higher_order.pade_cycles`)."""
    K = (order - 1) // 2
    return K - K // 2, K // 2


def _ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


def _words(order: int) -> str:
    """ "fifteenth order" for 15: the key of :data:`ORDERS` spelt out."""
    return next(key for key, n in ORDERS.items() if n == order).replace("_", " ")


#: Short labels (figure legends): "3rd order", ..., "Pade [4/3], order 15".
LABELS = {
    **{key: f"{_ordinal(n)} order" for key, n in ORDERS.items()},
    **{key: "Pade [{}/{}], order {}".format(*pade_degrees(n), n) for key, n in RESUMMATION.items()},
}
#: Names in words (the report): "exact third order" (beside the paper's approximate one), "fifth order", ...,
#: "Pade [4/3] in A^2 of the fifteenth order".
NAMES = {
    **{key: ("exact " if n == 3 else "") + _words(n) for key, n in ORDERS.items()},
    **{key: "Pade [{}/{}] in A^2 of the {}".format(*pade_degrees(n), _words(n)) for key, n in RESUMMATION.items()},
}
