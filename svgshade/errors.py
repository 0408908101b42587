"""The one error type svgshade raises for bad input.

Every problem a user can cause (a broken file, a click outside any area, a bad
option) is an :class:`InputError`. Its ``str()`` is the one line the CLI prints:
``FILE:LINE:COLUMN: message``, with whatever parts of the place are known.
Anything else that escapes the library is a bug in svgshade.
"""

from __future__ import annotations

from os import PathLike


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

    def __str__(self) -> str:
        place = [p for p in (self.source, self.line, self.column) if p is not None]
        prefix = ":".join(str(p) for p in place)
        return f"{prefix}: {self.message}" if prefix else self.message


class SeedError(InputError):
    """A click that is not inside a closed area of the drawing."""
