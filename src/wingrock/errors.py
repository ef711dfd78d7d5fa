"""The one error class for bad input: a single line ``<where>: <what> (<value>)``.

``where`` is ``file:line``, ``file`` or ``--config key=value``. Every check of the data file, the
configuration and the command line raises (a subclass of) :class:`InputError`, so the workflow can
print ``str(err)`` as the whole message, without stack frames.
"""

from __future__ import annotations

__all__ = ["InputError", "one_line"]


def one_line(text: str) -> str:
    """``text`` with its line breaks (and the indentation after them) folded into single spaces."""
    return " ".join(part.strip() for part in str(text).splitlines() if part.strip())


class InputError(ValueError):
    """A bad input value; ``str(err)`` is one line naming where it was given, what is wrong and the value."""

    def __init__(self, where: str, what: str, value: object = None):
        self.where, self.what, self.value = str(where), one_line(what), value
        text = f"{self.where}: {self.what}"
        super().__init__(text if value is None else f"{text} ({one_line(value)})")
