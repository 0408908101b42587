"""The ways a shade can be built, named once for the engine, jobs and the command line.

- ``surface`` (the default): where the form's inflated surface faces away from the light
  (:mod:`svgshade.geometry.surface`); one smooth shade that passes under details.
- ``chords``: Eq. 1 (Eq. 3) on every chord of the area along the light, the runs of
  chords closed and joined (:mod:`svgshade.shading.chordsweep`).
- ``walk``: the paper's single walk from the click (:mod:`svgshade.shading.walk`), the lobe
  around it.
"""

from __future__ import annotations

from typing import Literal, get_args

Construction = Literal["surface", "chords", "walk"]
CONSTRUCTIONS: tuple[Construction, ...] = get_args(Construction)
DEFAULT_CONSTRUCTION: Construction = "surface"
