"""Transform lists as SVG reads them: one with an error in it is no transform at all.

A ``transform`` (or ``gradientTransform``, ``patternTransform``) that is not a whole
transform list (``rotate(a)``, ``matrix(1 0 0)``, ``translate(20) junk``, ``rotate(45 50)``) is
ignored by resvg and by browsers: the element is drawn untransformed; so is one with a number
too large for a double (``translate(1e999)``). svgelements instead raises on some (an
IndexError, which refused the whole drawing) and half-reads others. So such an attribute is
taken as absent, wherever the package reads one (:func:`readable_transform`).
"""

from __future__ import annotations

import re

from .pathdata import finite_number_at, skip_separators

#: The attributes that hold a transform list.
TRANSFORM_ATTRIBUTES = ("transform", "gradientTransform", "patternTransform")
#: Each transform function and how many numbers it takes (SVG 1.1, section 7.6).
_ARGUMENTS = {
    "matrix": (6,),
    "translate": (1, 2),
    "scale": (1, 2),
    "rotate": (1, 3),
    "skewX": (1,),
    "skewY": (1,),
}
#: One function, after the white space and the one comma that may come before it.
_FUNCTION = re.compile(r"\s*(,?)\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^()]*)\)")


def readable_transform(text: str) -> bool:
    """Whether ``text`` is a whole transform list (white space and commas between its
    functions, each with as many numbers as it takes); an empty one is whole."""
    at = 0
    while text[at:].strip(" \t\r\n\f") not in ("", ","):  # resvg takes a comma after the last
        found = _FUNCTION.match(text, at)
        if found is None or (at == 0 and found.group(1)):  # nothing, or a comma before the first
            return False
        if _count(found.group(3)) not in _ARGUMENTS[found.group(2)]:
            return False
        at = found.end()
    return True


def _count(arguments: str) -> int:
    """How many numbers ``arguments`` lists, separated by white space, commas or their own
    signs and points; -1 when it holds anything else."""
    at, count = 0, 0
    while True:
        at = skip_separators(arguments, at)
        if at == len(arguments):
            return count
        found = finite_number_at(arguments, at)
        if found is None:  # not a number, or one too large for a double: an error, as in path data
            return -1
        at, count = found.end(), count + 1
