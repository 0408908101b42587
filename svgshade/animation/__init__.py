"""Floor 4, a job through its frames: section 5 of Hudon et al. (2018), and what goes round it.

``job`` reads and writes the job file; ``frames`` reads its frames (files or Inkscape layers);
``animate`` carries every shade and shadow through them; ``propagate`` is the paper's test
between two frames (section 5, Eqs. 6-8); ``correspond`` and ``motion`` match areas between
frames where that test fails; ``report`` writes what happened; ``shaded`` writes each shaded
frame; ``preview`` draws contact sheets, GIFs and light spheres.

Imports floors 0 to 3 only.
"""
