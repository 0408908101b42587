"""Floor 3, one shade or shadow in one frame: section 4 of Hudon et al. (2018).

``engine`` builds a shade by a construction (``surface``, the default: the form's surface
thresholded at ``n . l < 0``; ``chords``: Eq. 1 on every chord; ``walk``: the paper's walk,
section 4.2.1-2, in ``walk``); ``chordsweep`` sweeps an area's chords along the light and holds
Eq. 1 and Eq. 3 (written once in ``equations``); ``filter`` is the bilateral filter of
section 4.2.3; ``shadow`` casts a self-shadow from a drag (section 4.4, Eq. 5); ``tones`` reads
a second shadow, a highlight and a rim off the surface, and ``coat`` paints each tone in its
paint's own tone colour.

Imports floors 0 to 2 only.
"""
