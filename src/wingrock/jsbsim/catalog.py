"""Where JSBSim aircraft are: the installed jsbsim package's aircraft folder (found without importing
jsbsim, so that the workflow's start-up check stays light) and aircraft files given by path."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

from wingrock.errors import InputError

__all__ = ["package_root", "locate", "aircraft_names", "display"]


def package_root() -> Path:
    """The folder of the installed ``jsbsim`` package (its aircraft, engine and systems folders), found
    without importing it (the start-up checks of the workflow use it)."""
    spec = importlib.util.find_spec("jsbsim")
    if spec is None or spec.origin is None:
        raise InputError("jsbsim", "the jsbsim package is not installed (it is pinned in environment.txt)")
    return Path(spec.origin).resolve().parent


def locate(spec: str) -> Path:
    """The aircraft file of ``spec``: a name of the package's aircraft folder (``f16``) or a path."""
    path = Path(spec)
    if path.suffix == ".xml" or os.sep in spec:
        if not path.is_file():
            raise InputError(spec, "no such JSBSim aircraft file")
        return path
    candidate = package_root() / "aircraft" / spec / f"{spec}.xml"
    if not candidate.is_file():
        raise InputError(
            f"jsbsim:{spec}",
            "no such aircraft in the jsbsim package's aircraft folder",
            ", ".join(aircraft_names()[:8]) + ", ...",
        )
    return candidate


def aircraft_names() -> list[str]:
    """Every aircraft of the package's aircraft folder that has ``<name>/<name>.xml``."""
    root = package_root() / "aircraft"
    return sorted(d.name for d in root.iterdir() if (d / f"{d.name}.xml").is_file())


def display(text: str) -> str:
    """``text`` with the installed package's folder written ``<jsbsim>``, for reports that any machine reads."""
    return str(text).replace(str(package_root()), "<jsbsim>")
