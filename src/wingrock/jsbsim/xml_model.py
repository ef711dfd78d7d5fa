"""A JSBSim aircraft's aerodynamics read from its XML: the functions and tables of every force and moment,
evaluated here as JSBSim evaluates them (``FGFunction``, ``FGTable``), with every element kept at its line.

The import needs no JSBSim: it parses the configuration file (``<metrics>``, ``<mass_balance>``,
``<aerodynamics>``) with line numbers, so that a bad or unsupported file stops with one line naming the
file, the line and the element. What the functions read is sorted into

* the **state** of the motion (angle of attack, sideslip, body rates, dynamic pressure, ...): the variables
  of the project's frames;
* the aircraft's **metrics** (wing area, span, chord);
* the **functions** the file defines itself (``aero/function/...``), evaluated in turn;
* everything else, **held at its trim value** (control-surface positions, the Mach number, the height
  above ground of a ground-effect table, gear and speed-brake positions): the frames fly the trim's V at
  one altitude with the controls fixed, so these do not change; :attr:`AeroModel.held` lists each with why.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET
from xml.parsers import expat

import numpy as np

from wingrock.errors import InputError

__all__ = [
    "XmlError",
    "Document",
    "parse_document",
    "Table",
    "Function",
    "AeroModel",
    "STATE_PROPERTIES",
    "motion_state",
    "FORCE_AXES",
    "MOMENT_AXES",
    "read_aero",
    "length_ft",
]

#: Properties of the motion the frames vary, with how each follows from the state (alpha, beta, p, q, r
#: in rad and rad/s; V in ft/s; qbar in psf; b and cbar in ft; alphadot, betadot in rad/s).
STATE_PROPERTIES = {
    "aero/alpha-rad": lambda s: s["alpha"],
    "aero/alpha-deg": lambda s: np.degrees(s["alpha"]),
    "aero/beta-rad": lambda s: s["beta"],
    "aero/beta-deg": lambda s: np.degrees(s["beta"]),
    "aero/mag-beta-rad": lambda s: np.abs(s["beta"]),
    "aero/mag-beta-deg": lambda s: np.degrees(np.abs(s["beta"])),
    "velocities/p-aero-rad_sec": lambda s: s["p"],
    "velocities/q-aero-rad_sec": lambda s: s["q"],
    "velocities/r-aero-rad_sec": lambda s: s["r"],
    "velocities/p-rad_sec": lambda s: s["p"],
    "velocities/q-rad_sec": lambda s: s["q"],
    "velocities/r-rad_sec": lambda s: s["r"],
    "aero/qbar-psf": lambda s: s["qbar"],
    "aero/bi2vel": lambda s: s["b"] / (2 * s["V"]),
    "aero/ci2vel": lambda s: s["cbar"] / (2 * s["V"]),
    "velocities/vt-fps": lambda s: s["V"],
    "aero/alphadot-rad_sec": lambda s: s["alphadot"],
    "aero/betadot-rad_sec": lambda s: s["betadot"],
}


def motion_state(alpha, V, qbar, beta=0.0, p=0.0, q=0.0, r=0.0, alphadot=0.0, betadot=0.0) -> dict:
    """The state the frames evaluate the functions at (the keys :data:`STATE_PROPERTIES` read): angles (rad),
    body rates and angle rates (rad/s), speed (ft/s), dynamic pressure (psf); arrays broadcast."""
    return {
        "alpha": alpha,
        "beta": beta,
        "p": p,
        "q": q,
        "r": r,
        "V": V,
        "qbar": qbar,
        "alphadot": alphadot,
        "betadot": betadot,
    }


#: Force axes of ``<axis name=...>``: the three systems JSBSim accepts besides stability axes (which are
#: not supported here), each with its native-to-body sign convention.
FORCE_AXES = {
    "wind": ("DRAG", "SIDE", "LIFT"),
    "body": ("X", "Y", "Z"),
    "axial_normal": ("AXIAL", "SIDE", "NORMAL"),
}
#: Moment axes (body axes; JSBSim's ROLL, PITCH, YAW, or L, M, N).
MOMENT_AXES = (("ROLL", "PITCH", "YAW"), ("L", "M", "N"))
METRICS = {
    "metrics/Sw-sqft": "S",
    "metrics/bw-ft": "b",
    "metrics/cbarw-ft": "cbar",
}
_LENGTH_FT = {"FT": 1.0, "IN": 1.0 / 12.0, "M": 1.0 / 0.3048}
_AREA_FT2 = {"FT2": 1.0, "M2": 1.0 / 0.3048**2}
_UNARY = {
    "abs": np.abs,
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan": np.arctan,
    "exp": np.exp,
    "ln": np.log,
    "sqrt": np.sqrt,
    "sgn": np.sign,
    "toradians": np.radians,
    "todegrees": np.degrees,
}
_NARY = {"product", "sum", "difference", "quotient", "pow", "min", "max", "avg", "atan2"}


class XmlError(InputError):
    """A bad or unsupported JSBSim file: ``file:line: <element>: what``."""


@dataclass
class Document:
    """A parsed XML file with the line of each element."""

    path: str
    root: ET.Element
    lines: dict = field(repr=False)

    def where(self, elem: ET.Element) -> str:
        return f"{self.path}:{self.lines.get(elem, '?')}"

    def error(self, elem: ET.Element, what: str, value=None) -> XmlError:
        return XmlError(self.where(elem), f"<{elem.tag}> {what}", value)


def parse_document(path: str | os.PathLike) -> Document:
    """The XML file at ``path`` with every element's line; a file that is not XML stops at its line."""
    path = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise XmlError(path, "cannot read the JSBSim file", err.strerror) from None
    parser = expat.ParserCreate()
    lines: dict = {}
    stack: list[ET.Element] = []
    roots: list[ET.Element] = []

    def start(tag, attrs):
        elem = ET.Element(tag, attrs)
        lines[elem] = parser.CurrentLineNumber
        (stack[-1].append(elem) if stack else roots.append(elem))
        stack.append(elem)

    def end(tag):
        stack.pop()

    def text(data):
        if stack:
            elem = stack[-1]
            if len(elem):
                elem[-1].tail = (elem[-1].tail or "") + data
            else:
                elem.text = (elem.text or "") + data

    parser.StartElementHandler, parser.EndElementHandler, parser.CharacterDataHandler = start, end, text
    try:
        parser.Parse(data, True)
    except expat.ExpatError as err:
        raise XmlError(f"{path}:{err.lineno}", "not well-formed XML", expat.ErrorString(err.code)) from None
    return Document(path, roots[0], lines)


def _number(doc: Document, elem: ET.Element, text: str | None = None) -> float:
    raw = (elem.text if text is None else text) or ""
    try:
        value = float(raw.strip())
    except ValueError:
        raise doc.error(elem, "holds no number", raw.strip() or "empty") from None
    if not math.isfinite(value):
        raise doc.error(elem, "holds a number that is not finite", raw.strip())
    return value


def length_ft(doc: Document, elem: ET.Element) -> float:
    """A length element (``unit="IN"|"FT"|"M"``, default FT) in ft."""
    unit = elem.get("unit", "FT").upper()
    if unit not in _LENGTH_FT:
        raise doc.error(elem, "has a length unit this import does not know", unit)
    return _number(doc, elem) * _LENGTH_FT[unit]


@dataclass(frozen=True)
class Table:
    """An ``FGTable`` of one, two or three independent variables: linear interpolation between the
    breakpoints and the end values held outside them, as JSBSim does."""

    variables: tuple[str, ...]
    rows: np.ndarray
    columns: np.ndarray | None
    data: np.ndarray  # (rows,) or (rows, columns); for three variables the planes (Tables) below
    breakpoints: np.ndarray | None = None
    planes: tuple = ()

    @staticmethod
    def _weights(keys: np.ndarray, x):
        x = np.asarray(x, float)
        if len(keys) == 1:
            zeros = np.zeros(x.shape, int)
            return zeros, zeros, np.zeros(x.shape)
        i = np.clip(np.searchsorted(keys, x, side="right") - 1, 0, len(keys) - 2)
        f = np.clip((x - keys[i]) / (keys[i + 1] - keys[i]), 0.0, 1.0)
        return i, i + 1, f

    def _lookup2(self, data, r, c):
        i0, i1, fr = self._weights(self.rows, r)
        j0, j1, fc = self._weights(self.columns, c)
        top = data[i0, j0] * (1 - fc) + data[i0, j1] * fc
        bottom = data[i1, j0] * (1 - fc) + data[i1, j1] * fc
        return top * (1 - fr) + bottom * fr

    def __call__(self, *x):
        if self.planes:
            return self._lookup3(x)
        if self.columns is None:
            i0, i1, f = self._weights(self.rows, x[0])
            return self.data[i0] * (1 - f) + self.data[i1] * f
        return self._lookup2(self.data, x[0], x[1])

    def _lookup3(self, x):
        stacked = np.stack(np.broadcast_arrays(*[t(x[0], x[1]) for t in self.planes]))
        t = np.broadcast_to(np.asarray(x[2], float), stacked.shape[1:])
        k0, k1, fk = self._weights(self.breakpoints, t)
        low = np.take_along_axis(stacked, k0[None], 0)[0]
        high = np.take_along_axis(stacked, k1[None], 0)[0]
        return low * (1 - fk) + high * fk

    @classmethod
    def parse(cls, doc: Document, elem: ET.Element) -> Table:
        ivars = elem.findall("independentVar")
        if not 1 <= len(ivars) <= 3:
            raise doc.error(elem, "needs one to three <independentVar>", len(ivars))
        defaults = ("row", "column", "table")
        by_lookup = {v.get("lookup", defaults[k]): v for k, v in enumerate(ivars)}
        if len(by_lookup) != len(ivars) or not set(by_lookup) <= set(defaults[: len(ivars)]):
            raise doc.error(elem, "has repeated or unknown lookup attributes of its independent variables")
        order = [by_lookup[k] for k in defaults if k in by_lookup]
        variables = tuple((v.text or "").strip() for v in order)
        blocks = elem.findall("tableData")
        if not blocks:
            raise doc.error(elem, "has no <tableData>")
        grids = [cls._grid(doc, b) for b in blocks]
        if len(ivars) == 1:
            g = grids[0]
            if g.ndim != 2 or g.shape[1] != 2:
                raise doc.error(blocks[0], "of a one-variable table must hold pairs of numbers")
            return cls._checked(doc, elem, variables, g[:, 0], None, g[:, 1])
        mats = []
        for b, g in zip(blocks, grids):
            if g.ndim != 2 or g.shape[0] < 2:
                raise doc.error(b, "of a two-variable table needs a row of column keys and a row of data")
            mats.append(g)
        planes = [cls._checked(doc, b, variables[:2], m[1:, 0], m[0, 1:], m[1:, 1:]) for b, m in zip(blocks, mats)]
        if len(ivars) == 2:
            if len(planes) != 1:
                raise doc.error(elem, "of two variables has more than one <tableData>")
            return planes[0]
        bps = np.array([_number(doc, b, b.get("breakPoint")) for b in blocks])
        return cls._checked(doc, elem, variables, bps, None, np.zeros(len(bps)), bps, planes)

    @staticmethod
    def _grid(doc: Document, block: ET.Element) -> np.ndarray:
        lines = [ln.split() for ln in (block.text or "").strip().splitlines() if ln.split()]
        if not lines:
            raise doc.error(block, "is empty")
        try:
            numbers = [[float(v) for v in ln] for ln in lines]
        except ValueError as err:
            raise doc.error(block, "holds a value that is not a number", str(err).split(": ")[-1]) from None
        widths = {len(n) for n in numbers[1:]}
        if len(numbers) > 1 and len(numbers[0]) == len(numbers[1]) - 1:
            numbers[0] = [math.nan, *numbers[0]]
        if len(widths | {len(numbers[0])}) != 1:
            raise doc.error(block, "has rows of different lengths")
        return np.array(numbers)

    @classmethod
    def _checked(cls, doc, elem, variables, rows, cols, data, bps=None, planes=()) -> Table:
        for keys in (rows, cols, bps):
            if keys is not None and len(keys) > 1 and not np.all(np.diff(keys) > 0):
                raise doc.error(elem, "has breakpoints that do not increase", list(keys))
        if not np.all(np.isfinite(data)):
            raise doc.error(elem, "holds a value that is not finite")
        return cls(variables, rows, cols, data, bps, tuple(planes))


@dataclass(frozen=True)
class Function:
    """One ``<function>``: a tree of operations over properties, values and tables."""

    name: str
    node: tuple
    line: int

    def properties(self) -> set[str]:
        found: set[str] = set()

        def walk(n):
            kind = n[0]
            if kind == "property":
                found.add(n[1])
            elif kind == "table":
                found.update(n[1].variables)
            elif kind in ("op", "unary"):
                for c in n[2]:
                    walk(c)

        walk(self.node)
        return found

    def evaluate(self, read):
        """The function's value; ``read(name)`` gives each property's value (arrays broadcast)."""
        return _evaluate(self.node, read)


def _evaluate(node, read):
    kind = node[0]
    if kind == "value":
        return node[1]
    if kind == "property":
        return node[2] * read(node[1])
    if kind == "table":
        return node[1](*[read(v) for v in node[1].variables])
    args = [_evaluate(c, read) for c in node[2]]
    op = node[1]
    if kind == "unary":
        return _UNARY[op](args[0])
    if op == "product":
        out = args[0]
        for a in args[1:]:
            out = out * a
        return out
    if op == "sum":
        out = args[0]
        for a in args[1:]:
            out = out + a
        return out
    if op == "difference":
        out = args[0]
        for a in args[1:]:
            out = out - a
        return out
    if op == "quotient":
        return args[0] / args[1]
    if op == "pow":
        return args[0] ** args[1]
    if op == "atan2":
        return np.arctan2(args[0], args[1])
    if op == "min":
        return np.minimum.reduce(np.broadcast_arrays(*args))
    if op == "max":
        return np.maximum.reduce(np.broadcast_arrays(*args))
    return sum(args) / len(args)  # avg


def _node(doc: Document, elem: ET.Element) -> tuple:
    tag = elem.tag
    if tag in ("value", "v"):
        return ("value", _number(doc, elem))
    if tag in ("property", "p"):
        name = (elem.text or "").strip()
        sign = -1.0 if name.startswith("-") else 1.0
        name = name.lstrip("-")
        if not name:
            raise doc.error(elem, "names no property")
        return ("property", name, sign)
    if tag in ("table", "t"):
        return ("table", Table.parse(doc, elem))
    children = [c for c in elem if c.tag != "description"]
    if tag in _UNARY:
        if len(children) != 1:
            raise doc.error(elem, "takes exactly one argument", len(children))
        return ("unary", tag, (_node(doc, children[0]),))
    if tag in _NARY:
        two = ("quotient", "pow", "atan2")
        if not children or (tag in two and len(children) != 2):
            raise doc.error(elem, "has the wrong number of arguments", len(children))
        return ("op", tag, tuple(_node(doc, c) for c in children))
    raise doc.error(
        elem,
        "is a function element this import does not support (supported: value, property, "
        "table, " + ", ".join(sorted(_NARY | set(_UNARY))) + ")",
    )


def _function(doc: Document, elem: ET.Element, name: str) -> Function:
    body = [c for c in elem if c.tag != "description"]
    if len(body) != 1:
        raise doc.error(elem, "must hold exactly one operation, value, property or table", len(body))
    return Function(name, _node(doc, body[0]), doc.lines.get(elem, 0))


@dataclass
class AeroModel:
    """The aerodynamics of a JSBSim aircraft, as the project evaluates them.

    ``forces`` and ``moments`` map each native axis name to the names of its functions; ``force_axes``
    is the key of :data:`FORCE_AXES`. ``metrics``: S (ft^2), b, cbar (ft); ``aero_rp``: the aerodynamic
    reference point in the structural frame (ft). ``held`` lists every property the functions read that the
    frames hold at its trim value, with the reason.
    """

    path: str
    name: str
    metrics: dict
    aero_rp: tuple
    force_axes: str
    forces: dict
    moments: dict
    functions: dict
    held: dict
    notes: list
    scales: dict = field(default_factory=dict)

    def scaled(self, scales: dict) -> AeroModel:
        """The same aircraft with the named axis functions multiplied by the given factors (a sensitivity's
        variant; the file's own helper functions are not scaled)."""
        unknown = set(scales) - {n for names in {**self.forces, **self.moments}.values() for n in names}
        if unknown:
            raise KeyError(f"no axis function {sorted(unknown)[0]!r} in {self.path}")
        return dataclasses.replace(self, scales={**self.scales, **scales})

    def reads(self) -> set[str]:
        out: set[str] = set()
        for f in self.functions.values():
            out |= f.properties()
        return out - set(self.functions)

    def evaluator(self, state: dict, held: dict):
        """A reader of property values for :meth:`Function.evaluate`: the state (:data:`STATE_PROPERTIES`),
        the metrics, the functions of the file (evaluated once each) and the ``held`` values."""
        cache: dict = {}
        full = {**state, **{k: self.metrics[k] for k in ("b", "cbar")}}

        def read(name):
            if name in cache:
                return cache[name]
            if name in STATE_PROPERTIES:
                value = STATE_PROPERTIES[name](full)
            elif name in METRICS:
                value = self.metrics[METRICS[name]]
            elif name in self.functions:
                value = self.functions[name].evaluate(read)
            elif name in held:
                value = held[name]
            else:
                raise KeyError(f"{self.path}: the frames have no value of property {name!r}")
            cache[name] = value
            return value

        return read

    def axis_sums(self, state: dict, held: dict) -> dict:
        """The native force and moment of each axis (lbf, lbf ft) at ``state``."""
        read = self.evaluator(state, held)
        out = {}
        for axis, names in {**self.forces, **self.moments}.items():
            total = 0.0
            for n in names:
                total = total + self.scales.get(n, 1.0) * self.functions[n].evaluate(read)
            out[axis] = total
        return out

    def body_loads(self, state: dict, held: dict, cg_ft=None):
        """Body-axis force (lbf) and moment (lbf ft) about the c.g. at ``cg_ft`` (structural frame, ft;
        None: about the aerodynamic reference point), as ``FGAerodynamics`` forms them."""
        sums = self.axis_sums(state, held)
        a, b = np.asarray(state["alpha"], float), np.asarray(state["beta"], float)
        names = FORCE_AXES[self.force_axes]
        f1, f2, f3 = (sums.get(n, 0.0) for n in names)
        if self.force_axes == "wind":
            w = (-f1, f2, -f3)
            ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
            fx = ca * cb * w[0] - ca * sb * w[1] - sa * w[2]
            fy = sb * w[0] + cb * w[1]
            fz = sa * cb * w[0] - sa * sb * w[1] + ca * w[2]
        elif self.force_axes == "axial_normal":
            fx, fy, fz = -f1, f2, -f3
        else:
            fx, fy, fz = f1, f2, f3
        moment_names = next(m for m in MOMENT_AXES if any(n in self.moments for n in m))
        mx, my, mz = (sums.get(n, 0.0) for n in moment_names)
        if cg_ft is not None:
            rx, ry, rz = (
                -(self.aero_rp[0] - cg_ft[0]),
                self.aero_rp[1] - cg_ft[1],
                -(self.aero_rp[2] - cg_ft[2]),
            )
            mx, my, mz = mx + ry * fz - rz * fy, my + rz * fx - rx * fz, mz + rx * fy - ry * fx
        return np.array([fx, fy, fz]), np.array([mx, my, mz])

    def to_dict(self) -> dict:
        return {
            "path": self.path,
            "name": self.name,
            "metrics": self.metrics,
            "aero_rp_ft": list(self.aero_rp),
            "force_axes": self.force_axes,
            "forces": self.forces,
            "moments": self.moments,
            "functions": {n: {"line": f.line, "reads": sorted(f.properties())} for n, f in self.functions.items()},
            "held": self.held,
            "notes": self.notes,
        }


def _held_reason(name: str) -> str:
    if name.startswith("fcs/"):
        return "control-surface or FCS output: fixed at its trim value (open loop)"
    if name.startswith("velocities/mach"):
        return "Mach number: evaluated at the trim's Mach number (the frames fly the trim's V)"
    if name.startswith("aero/h_b") or "ground" in name:
        return "height above ground (ground effect): evaluated at the trim altitude"
    if name.startswith("gear/"):
        return "landing gear: held at its trim position"
    if name.startswith("propulsion/"):
        return "engine output: held at its trim value"
    return "not a state of the frames: held at its trim value"


def read_aero(path: str | os.PathLike) -> AeroModel:
    """Import the aerodynamics of the JSBSim aircraft file ``path``."""
    doc = parse_document(path)
    root = doc.root
    if root.tag != "fdm_config":
        raise doc.error(root, "is not a JSBSim aircraft (the root element must be <fdm_config>)")
    metrics_el = root.find("metrics")
    if metrics_el is None:
        raise doc.error(root, "has no <metrics>")
    metrics = {}
    for tag, key in (("wingarea", "S"), ("wingspan", "b"), ("chord", "cbar")):
        el = metrics_el.find(tag)
        if el is None:
            raise doc.error(metrics_el, f"has no <{tag}>")
        if key == "S":
            unit = el.get("unit", "FT2").upper()
            if unit not in _AREA_FT2:
                raise doc.error(el, "has an area unit this import does not know", unit)
            metrics[key] = _number(doc, el) * _AREA_FT2[unit]
        else:
            metrics[key] = length_ft(doc, el)
        if metrics[key] <= 0:
            raise doc.error(el, "must be positive", metrics[key])
    rp = None
    for loc in metrics_el.findall("location"):
        if loc.get("name") == "AERORP":
            rp = loc
    if rp is None:
        raise doc.error(metrics_el, 'has no <location name="AERORP">')
    unit = rp.get("unit", "IN").upper()
    if unit not in _LENGTH_FT:
        raise doc.error(rp, "has a length unit this import does not know", unit)
    aero_rp = tuple((_number(doc, rp.find(c)) if rp.find(c) is not None else 0.0) * _LENGTH_FT[unit] for c in "xyz")
    aero = root.find("aerodynamics")
    if aero is None:
        raise doc.error(root, "has no <aerodynamics>")
    functions: dict[str, Function] = {}
    for el in aero.findall("function"):
        name = el.get("name") or f"aero/function/line{doc.lines.get(el)}"
        functions[name] = _function(doc, el, name)
    forces: dict[str, list] = {}
    moments: dict[str, list] = {}
    notes = []
    all_force = {n for axes in FORCE_AXES.values() for n in axes}
    all_moment = {n for axes in MOMENT_AXES for n in axes}
    for ax in aero.findall("axis"):
        name = (ax.get("name") or "").upper()
        if name not in all_force | all_moment:
            raise doc.error(ax, "names an axis this import does not support (stability axes are not)", name)
        if ax.get("frame", "").upper() not in ("", "BODY"):
            raise doc.error(ax, "has a frame this import does not support", ax.get("frame"))
        target = forces if name in all_force else moments
        for el in ax.findall("function"):
            fname = el.get("name") or f"{name}/line{doc.lines.get(el)}"
            functions[fname] = _function(doc, el, fname)
            target.setdefault(name, []).append(fname)
        for other in ax:
            if other.tag not in ("function", "description", "documentation"):
                raise doc.error(other, "is an axis element this import does not support")
    force_axes = None
    for key, names in FORCE_AXES.items():
        if set(forces) <= set(names) and (set(forces) - {"SIDE"} or key == "wind"):
            force_axes = key
            break
    if force_axes is None:
        raise doc.error(aero, "mixes force axes of different systems", sorted(forces))
    if not any(set(moments) <= set(m) for m in MOMENT_AXES):
        raise doc.error(aero, "mixes moment axes of different names", sorted(moments))
    for el in aero:
        if el.tag not in ("function", "axis", "alphalimits", "hysteresis_limits", "description", "documentation"):
            if el.tag == "aero_ref_pt_shift_x":
                raise doc.error(el, "(a moving reference point) is not supported by this import")
            notes.append(f"{doc.where(el)}: <{el.tag}> ignored by the import")
    model = AeroModel(
        str(path),
        root.get("name", Path(path).stem),
        metrics,
        aero_rp,
        force_axes,
        forces,
        moments,
        functions,
        {},
        notes,
    )
    for name in sorted(model.reads()):
        if name not in STATE_PROPERTIES and name not in METRICS:
            model.held[name] = _held_reason(name)
    return model
