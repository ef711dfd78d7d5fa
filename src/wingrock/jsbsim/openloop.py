"""The open-loop variant of a JSBSim aircraft: the bare airframe with its controls fixed at trim.

Wing rock is a property of the airframe with the controls held, but a modern fighter's flight control
system (the F-16's roll-rate, yaw-rate and g/alpha loops) moves every surface the aerodynamics read. The
variant is derived from the aircraft's own XML by one transformation, written to a new aircraft folder
(the original is never touched):

1. The ``<flight_control>`` and ``<autopilot>`` elements are replaced by one channel ``open loop``.
2. Each primary surface the aerodynamics read (a property ``fcs/...`` whose name holds ``elevator``,
   ``aileron`` or ``rudder``) follows the pilot's command plus its trim command, clipped to [-1, 1], through
   an ``aerosurface_scale`` with the range of the original component that wrote it (its ``<range>`` or
   ``<clipto>``, or that of the first component upstream that has one; radians, degrees, or +-1 for a
   normalised position); a right aileron takes the negative command, as JSBSim's convention has
   it. FGTrim adjusts these commands, and nothing changes them afterwards: the surfaces stay at trim.
3. The throttle position of every engine is the throttle command times the gain of the original
   throttle channel (1 where it has none).
4. Every other FCS output the aerodynamics read (leading- and trailing-edge flaps, flaperons, speed
   brakes, ...) is held at a property ``fcs/openloop/hold/<name>``, which :mod:`wingrock.jsbsim.fdm` sets
   at each trim to the value the original flight control system outputs at the trimmed state.
5. The trim's angle-of-attack range (``<alphalimits>`` of ``<aerodynamics>``; JSBSim's default is -5 to 20
   deg) is widened to :data:`ALPHA_LIMITS_DEG`.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from xml.etree import ElementTree as ET

from wingrock.jsbsim.xml_model import AeroModel, Document, XmlError, parse_document, read_aero

__all__ = ["ALPHA_LIMITS_DEG", "PRIMARY", "HOLD_PREFIX", "OpenLoop", "write_open_loop", "surface_ranges"]

#: The trim's angle-of-attack limits of the variant (deg).
ALPHA_LIMITS_DEG = (-20.0, 90.0)
#: Primary surfaces by the word in their property name: the pilot command and the trim command they follow.
PRIMARY = {
    "elevator": ("fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm"),
    "aileron": ("fcs/aileron-cmd-norm", "fcs/roll-trim-cmd-norm"),
    "rudder": ("fcs/rudder-cmd-norm", "fcs/yaw-trim-cmd-norm"),
}
#: Where the held FCS outputs are set.
HOLD_PREFIX = "fcs/openloop/hold/"


class OpenLoop(dict):
    """What the transformation did: ``xml`` (the variant's file), ``name`` (its model name), ``driven``
    ({surface property: [command, trim command, range min, range max]}), ``held`` ([property]),
    ``throttle_gain``, ``removed`` ([element]), ``alpha_limits_deg``."""


def _writer(fcs: ET.Element, prop: str):
    """The component of ``fcs`` that writes property ``prop`` (by its name or an <output>)."""
    for comp in fcs.iter():
        if comp.get("name", "").strip() == prop:
            return comp
        for out in comp.findall("output"):
            if (out.text or "").strip() == prop:
                return comp
    return None


def _range_of(comp: ET.Element):
    for tag in ("range", "clipto"):
        el = comp.find(tag)
        if el is not None and el.find("min") is not None and el.find("max") is not None:
            try:
                return tuple(float((el.find(k).text or "").strip()) for k in ("min", "max"))
            except ValueError:
                return None  # a range given by properties: look further upstream
    return None


def surface_ranges(doc: Document, fcs: ET.Element | None, prop: str) -> tuple[float, float]:
    """The output range of surface ``prop`` in the original FCS: the ``<range>`` of the aerosurface_scale
    (or the ``<clipto>`` of the component) that writes it, else of the first such component upstream of it."""
    if prop.endswith("-norm"):
        return (-1.0, 1.0)
    comp = _writer(fcs, prop) if fcs is not None else None
    first, seen = comp, set()
    while comp is not None and id(comp) not in seen:
        seen.add(id(comp))
        found = _range_of(comp)
        if found is not None:
            return found
        inputs = [(i.text or "").strip().lstrip("-") for i in comp.findall("input")]
        comp = next((c for c in (_writer(fcs, i) for i in inputs) if c is not None), None)
    where = doc.where(first) if first is not None else doc.path
    raise XmlError(
        where,
        f"no component with a <range> or <clipto> writes the surface {prop} or feeds it, so its "
        "open-loop command cannot be scaled",
    )


def _throttle_gain(fcs: ET.Element | None) -> float:
    if fcs is None:
        return 1.0
    for comp in fcs.iter():
        outs = [(o.text or "").strip() for o in comp.findall("output")]
        if any(o.startswith("fcs/throttle-pos-norm") for o in outs) and comp.tag == "pure_gain":
            return float((comp.find("gain").text or "1").strip())
    return 1.0


def _sub(parent, tag, text=None, **attrib):
    el = ET.SubElement(parent, tag, attrib)
    if text is not None:
        el.text = str(text)
    return el


def write_open_loop(
    xml_path: str | os.PathLike, out_dir: str | os.PathLike, aero: AeroModel | None = None, engines: int | None = None
) -> OpenLoop:
    """Write the open-loop variant of the aircraft file ``xml_path`` into the aircraft folder ``out_dir``
    (``<out_dir>/<name>_openloop.xml``, beside a copy of the original folder's subfolders)."""
    doc = parse_document(xml_path)
    aero = aero or read_aero(xml_path)
    root = doc.root
    src_dir = Path(xml_path).resolve().parent
    name = f"{Path(xml_path).stem}_openloop"
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for sub in src_dir.iterdir():
        if sub.is_dir() and not (out / sub.name).exists():
            shutil.copytree(sub, out / sub.name)
    fcs = root.find("flight_control")
    removed = []
    for tag in ("flight_control", "autopilot"):
        for el in root.findall(tag):
            if el.get("file"):
                raise doc.error(el, "is kept in a separate file, which this import does not read", el.get("file"))
            removed.append(f"{doc.where(el)}: <{tag}>")
    index = min(
        [list(root).index(el) for el in root.findall("flight_control") + root.findall("autopilot")], default=len(root)
    )
    for tag in ("flight_control", "autopilot"):
        for el in root.findall(tag):
            root.remove(el)
    # fcs/mag-*: magnitudes JSBSim derives from the positions themselves, not outputs of the FCS
    surfaces = sorted(p for p in aero.held if p.startswith("fcs/") and not p.startswith("fcs/mag-"))
    for system in root.findall("system"):
        for p in surfaces:
            if _writer(system, p) is not None:
                raise doc.error(system, f"writes the surface {p}, which the open-loop variant must hold")
    new = ET.Element("flight_control", {"name": "open loop"})
    channel = _sub(new, "channel", name="open loop")
    driven, held = {}, []
    for p in surfaces:
        word = next((w for w in PRIMARY if w in p.split("/")[-1]), None)
        key = p.split("/")[-1]
        if word is None:
            hold = HOLD_PREFIX + key
            _sub(new, "property", hold, value="0")
            comp = _sub(channel, "pure_gain", name=f"fcs/openloop/{key}-held")
            _sub(comp, "input", hold)
            _sub(comp, "gain", 1)
            _sub(comp, "output", p)
            held.append(p)
            continue
        cmd, trim = PRIMARY[word]
        lo, hi = surface_ranges(doc, fcs, p)
        summer = _sub(channel, "summer", name=f"fcs/openloop/{key}-cmd")
        sign = "-" if "right" in key else ""
        _sub(summer, "input", sign + cmd)
        _sub(summer, "input", sign + trim)
        clip = _sub(summer, "clipto")
        _sub(clip, "min", -1)
        _sub(clip, "max", 1)
        scale = _sub(channel, "aerosurface_scale", name=f"fcs/openloop/{key}")
        _sub(scale, "input", f"fcs/openloop/{key}-cmd")
        rng = _sub(scale, "range")
        _sub(rng, "min", lo)
        _sub(rng, "max", hi)
        _sub(scale, "output", p)
        driven[p] = [sign + cmd, sign + trim, lo, hi]
    gain = _throttle_gain(fcs)
    n_engines = len(root.findall("propulsion/engine")) if engines is None else engines
    for i in range(n_engines):
        comp = _sub(channel, "pure_gain", name=f"fcs/openloop/throttle-{i}")
        _sub(comp, "input", f"fcs/throttle-cmd-norm[{i}]")
        _sub(comp, "gain", gain)
        _sub(comp, "output", f"fcs/throttle-pos-norm[{i}]")
    root.insert(index, new)
    aero_el = root.find("aerodynamics")
    for el in aero_el.findall("alphalimits"):
        aero_el.remove(el)
    limits = _sub(aero_el, "alphalimits", unit="DEG")
    aero_el.remove(limits)
    aero_el.insert(0, limits)
    _sub(limits, "min", ALPHA_LIMITS_DEG[0])
    _sub(limits, "max", ALPHA_LIMITS_DEG[1])
    path = out / f"{name}.xml"
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return OpenLoop(
        xml=str(path),
        name=name,
        driven=driven,
        held=held,
        throttle_gain=gain,
        removed=removed,
        alpha_limits_deg=list(ALPHA_LIMITS_DEG),
    )
