"""Floor 1, reading and writing SVG safely: drawing in, shaded drawing out.

``safexml`` parses with entities off and no network; ``files`` writes atomically and never over
an input; ``budget`` and ``limits`` bound what a file may expand into; ``reader`` turns a file into
a :class:`~svgshade.drawing.Drawing` (``flatten``, ``pathdata``, ``clips``, ``gradients``,
``layers`` and ``namespaces`` serve it); ``writer`` and ``splice`` write the shading layer back
into the untouched document; ``render`` draws SVG to pixels with resvg.

Imports only the plain values of :mod:`svgshade` (floor 0).
"""
