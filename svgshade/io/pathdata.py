"""Path data svgelements cannot compute, made computable without changing what it draws.

Path data with an error is drawn up to the error, as SVG says (:func:`drawable_prefix`).

An elliptical arc whose radii are too small to reach its end point is drawn, per SVG
(implementation notes, F.6.6), with its radii scaled up until they do: only their ratio
matters. svgelements squares the radii on the way, and radii such as ``1e-200`` underflow
to zero and divide by it. :func:`with_tiny_arcs_rescaled` scales such radii up (the ratio
kept) to ones that still cannot reach, so the arc drawn is the same.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator

#: Radii with a larger of the two below this are rescaled (to exactly this).
TINY_RADIUS = 1e-9
_ARITY = {"m": 2, "l": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "t": 2, "a": 7, "z": 0}
#: A number as SVG writes one in path data and transform lists (sign, digits, point, exponent).
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
#: What may separate numbers: white space and commas.
SEPARATORS = " \t\r\n\f,"


def finite_number_at(text: str, at: int) -> re.Match[str] | None:
    """The number written at ``at`` in ``text`` (:data:`NUMBER`), or ``None`` for none, or for
    one too large for a double (``1e999``): an error, as resvg and browsers read it."""
    found = NUMBER.match(text, at)
    return found if found is not None and math.isfinite(float(found.group())) else None


def skip_separators(d: str, at: int) -> int:
    """Where the first character of ``d`` from ``at`` that separates nothing is."""
    while at < len(d) and d[at] in SEPARATORS:
        at += 1
    return at


_S = r"[ \t\r\n\f,]*+"
_N = f"(?>{NUMBER.pattern})"  # atomic: "12" is one number, never two
_FLAG = r"[01]"
_GROUPS = {"MmLlTt": 2 * [_N], "HhVv": [_N], "Cc": 6 * [_N], "SsQq": 4 * [_N], "Aa": [_N, _N, _N, _FLAG, _FLAG, _N, _N]}
_COMMAND = (
    "|".join(f"[{letters}](?:{''.join(_S + a for a in arguments)})++" for letters, arguments in _GROUPS.items())
    + "|[Zz]"
)
#: What may be a number too large for a double: an exponent of three digits, or 309 digits.
#: Two patterns, each asked only where it could match: an alternation of them cost the regex
#: engine its literal prefix scan (0.19 s on 8.5 MB of real path data, where these take 0.06).
_BIG_EXPONENT = re.compile(r"[eE][-+]?\d{3}")
_LONG_DIGITS = re.compile(r"\d{309}")
#: Path data that is whole, as :func:`drawable_prefix` reads it, matched in one pass: most is.
_WHOLE = re.compile(f"{_S}(?:[Mm](?:{''.join(_S + _N for _ in range(2))})++(?:{_S}(?:{_COMMAND}))*+)?{_S}")


def drawable_prefix(d: str) -> str | None:
    """``d`` cut where it stops being path data, or ``None`` when it is whole.

    SVG draws a path "up to (but not including) the path command containing the first error"
    (SVG 1.1, implementation notes F.2), as browsers do. svgelements instead raises on some
    errors, refusing the whole drawing (a relative ``h`` with no number), and on others
    leaves a point with a coordinate unset. So the data is cut at the end of its last whole
    segment: before an unknown letter or a stray character, a command with no arguments or
    too few, a number too large for a double (``1e999``: browsers and resvg take it for an
    error; svgelements made it an infinite arc radius and divided by it), or data that does
    not start with a moveto."""
    # In one pass of the regex engine; only the rest is read command by command.
    return None if whole_in_one_pass(d) else _cut(d)


def whole_in_one_pass(d: str) -> bool:
    """Whether path data ``d`` is whole by one pass of the regex engine (most is): every
    command with its arguments, and no number that may be too large for a double. What is
    not may still be whole: :func:`drawable_prefix` then reads it command by command."""
    return _WHOLE.fullmatch(d) is not None and not _may_overflow(d)


def _may_overflow(d: str) -> bool:
    """Whether path data ``d`` may hold a number too large for a double."""
    if ("e" in d or "E" in d) and _BIG_EXPONENT.search(d) is not None:
        return True
    return len(d) >= 309 and _LONG_DIGITS.search(d) is not None


def _cut(d: str) -> str | None:
    """:func:`drawable_prefix`, command by command."""
    at, command, index, good = skip_separators(d, 0), "", 0, 0
    while at < len(d):
        if d[at].isalpha():
            if command and command != "z" and (index == 0 or index % _ARITY[command]):
                break  # the command before had no arguments, or too few
            command, index = d[at].lower(), 0
            if command not in _ARITY or (good == 0 and command != "m"):
                break
            at = skip_separators(d, at + 1)
            if command == "z":
                good = at
            continue
        if not command or command == "z":
            break  # a number with no command, or after a closepath
        position = index % _ARITY[command]
        if command == "a" and position in (3, 4):
            if d[at] not in "01":
                break
            end = at + 1
        else:
            found = finite_number_at(d, at)
            if found is None:
                break
            end = found.end()
        index += 1
        if index % _ARITY[command] == 0:
            good = end
        at = skip_separators(d, end)
    else:
        if not command or command == "z" or (index and index % _ARITY[command] == 0):
            return None  # whole
    return d[:good].rstrip(SEPARATORS)


def with_tiny_arcs_rescaled(d: str) -> str | None:
    """``d`` with every arc's too-small radii scaled up (see the module docstring), or
    ``None`` when it has none (or cannot be read: svgelements will say why)."""
    spans: list[tuple[int, int, str]] = []
    radii: list[tuple[int, int, float]] = []
    try:
        for command, position, start, end, value in _arguments(d):
            if command == "a" and position in (0, 1):
                radii.append((start, end, value))
                if position == 1:
                    spans += _rescaled(radii)
                    radii = []
    except ValueError:
        return None
    if not spans:
        return None
    out, last = [], 0
    for start, end, text in spans:
        out += [d[last:start], text]
        last = end
    return "".join([*out, d[last:]])


def _arguments(d: str) -> Iterator[tuple[str, int, int, int, float]]:
    """Each argument of the path data: its command (lower case), its place among that
    command's arguments, where it is in ``d``, and its value (an arc's flags are one
    character, maybe unseparated). Raises ValueError where ``d`` cannot be read."""
    at, command, index = skip_separators(d, 0), "", 0
    while at < len(d):
        if d[at].isalpha():
            command, index = d[at].lower(), 0
            if command not in _ARITY:
                raise ValueError(command)
            at = skip_separators(d, at + 1)
            continue
        if not command or _ARITY[command] == 0:
            raise ValueError(d[at])
        position = index % _ARITY[command]
        if command == "a" and position in (3, 4):
            if d[at] not in "01":
                raise ValueError(d[at])
            start, end, value = at, at + 1, float(d[at])
        else:
            found = NUMBER.match(d, at)
            if found is None:
                raise ValueError(d[at])
            start, end, value = found.start(), found.end(), float(found.group(0))
        yield command, position, start, end, value
        at, index = skip_separators(d, end), index + 1


def _rescaled(radii: list[tuple[int, int, float]]) -> list[tuple[int, int, str]]:
    """The replacements for one arc's (rx, ry) when they are tiny and non-zero."""
    largest = max(abs(r) for _, _, r in radii)
    if largest == 0 or largest >= TINY_RADIUS or any(r == 0 for _, _, r in radii):
        return []  # fine as they are, or a zero radius: a straight line, which svgelements draws
    return [(start, end, repr(abs(r) / largest * TINY_RADIUS)) for start, end, r in radii]
