"""How Inkscape layer labels compare: the one rule the data model and the layers share.

Its own module, importing nothing, so that the command line can read layer names without
loading any geometry library.
"""

from __future__ import annotations


def same_label(a: str, b: str) -> bool:
    """Whether two layer labels name the same layer (labels compare case-insensitively)."""
    return a.casefold() == b.casefold()
