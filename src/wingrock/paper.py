"""What the paper states for its aircraft, read from the [stated] section of the data file.

The data file (``data/generic_fighter.txt``) is the source of truth; this module only names its
values for the modules that still import them.
"""

from pathlib import Path

from .aircraft import parse

__all__ = ["DATA_FILE", "ONSET_DEG", "STABLE_DEG", "WING_ROCK_DEG", "LIMIT_CYCLE_DEG"]

#: The paper's aircraft.
DATA_FILE = Path(__file__).resolve().parents[2] / "data" / "generic_fighter.txt"
_STATED = parse(DATA_FILE).stated
#: "the onset of wing rock (mu = 0) in this case is alpha0 = 29.23 deg" (Sec. IV, Fig. 4).
ONSET_DEG = _STATED["onset_deg"]
#: Sec. IV: "The response is stable for 29.1 deg and shows wing rock for alpha0 = 29.4 deg"; 31 deg limit cycle.
STABLE_DEG, WING_ROCK_DEG, LIMIT_CYCLE_DEG = (_STATED[k] for k in ("stable_deg", "wing_rock_deg", "limit_cycle_deg"))
