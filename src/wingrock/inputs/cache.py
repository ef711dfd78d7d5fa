"""Where the compile cache lives: a setting of the environment, read by the checks at start and by the code
generator (:mod:`wingrock.numerics.codegen`), which keeps the compiled code there."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["CACHE_ENV", "default_cache_dir"]

#: Environment variable that overrides :func:`default_cache_dir`.
CACHE_ENV = "WINGROCK_CACHE_DIR"


def default_cache_dir() -> Path:
    """``$WINGROCK_CACHE_DIR``, else ``$XDG_CACHE_HOME/wingrock/rhs``, else ``~/.cache/wingrock/rhs``:
    one folder per user and machine, outside the clone, shared by every build and job."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "wingrock" / "rhs"
