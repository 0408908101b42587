"""Floor 5, the things people run on top of jobs.

``variations`` sweeps a job under many lights (locally, in ``pools`` of processes, or on a
Dask ``cluster``); ``studio`` and ``studio_server`` are the interactive studio, ``relight`` its
live path; ``demo`` is ``svgshade demo``; ``extension`` installs the Inkscape extension;
``recolor`` repaints a palette-painted output for another palette.

Imports every floor below.
"""
