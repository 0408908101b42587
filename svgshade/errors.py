"""The one error type svgshade raises for bad input.

Every problem a user can cause (a broken file, a click outside any area, a bad
option) is an :class:`InputError`. Its ``str()`` is the one line the CLI prints:
``FILE:LINE:COLUMN: message``, with whatever parts of the place are known.
Anything else that escapes the library is a bug in svgshade.

That line is made printable (:func:`printable`): a file name holding a newline or
an ANSI escape can neither forge a second line nor drive the terminal.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from os import PathLike

#: Control characters (C0, DEL, C1) and the bidirectional overrides that reorder text.
_UNPRINTABLE = re.compile("[\x00-\x1f\x7f-\x9f\u200e\u200f\u202a-\u202e\u2066-\u2069]")


def printable(text: str) -> str:
    """``text`` with every control character written as its escape (``\\n``, ``\\x1b``)."""
    return _UNPRINTABLE.sub(lambda found: found.group(0).encode("unicode_escape").decode("ascii"), text)


class InputError(Exception):
    """Bad input, with the place it was found.

    ``source`` is a file name (or a short description such as ``--seed``);
    ``line`` and ``column`` are 1-based where known.
    """

    def __init__(
        self,
        message: str,
        source: str | PathLike[str] | None = None,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.source = None if source is None else str(source)
        self.line = line
        self.column = column
        self.lines: tuple[str, ...] | None = None

    @classmethod
    def many(cls, lines: Sequence[str]) -> InputError:
        """Several mistakes at once (a job file's), one line each as given."""
        error = cls("\n".join(lines))
        error.lines = tuple(lines)
        return error

    def __str__(self) -> str:
        if self.lines is not None:
            return "\n".join(printable(line) for line in self.lines)
        place = [p for p in (self.source, self.line, self.column) if p is not None]
        prefix = ":".join(str(p) for p in place)
        return printable(f"{prefix}: {self.message}" if prefix else self.message)


class SeedError(InputError):
    """A click that is not inside a closed area of the drawing."""
