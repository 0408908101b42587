"""Floor 2, what a paint bucket sees: the ink, the areas it closes, and the forms in them.

``ink`` turns strokes and fills into ink; ``visible`` works out what each shape shows in
painter's order; ``gaps`` closes small gaps in line art; ``canvas`` and ``overlay`` are the
robust set operations; ``areas`` finds the closed area around a click and its form (the
silhouette an artist shades as one thing); ``surface`` inflates a form into the field of
normals every shade is read off, and ``parts`` finds the necks that part a form into
volumes; ``rays`` are an area's walls; ``fills`` says which paint lies under a point;
``catalog`` numbers and maps every area (``svgshade areas``).

Imports floors 0 and 1 only.
"""
