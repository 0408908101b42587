#!/usr/bin/env python3
"""svgshade in Inkscape: Extensions > Shading > Shade... and Shade animation...

Built on inkex, as Inkscape's own extensions are. It runs the ``svgshade`` command it
finds on PATH, so Inkscape's bundled Python needs none of svgshade's dependencies, and
it puts back only what svgshade wrote: the ``Shading`` layer (one in each frame layer
for an animation), replacing the one from an earlier run. Everything else in the
document stays as it is. An error shows in Inkscape's message box as the one line the
command prints; with ``SVGSHADE_INKSCAPE_ERRORS=FILE`` set, it is written to FILE
instead and the document is left as it was: Inkscape's box waits for a click even in a
``--batch-process`` run (anything on an extension's stderr opens it), which would hang a
script for ever.

Clicks: each selected shape is a seed in the area it paints or encloses (``--seed
id:NAME``), each other selected object (a group, a clone) one at its centre; a selected
line (two points) is a shadow drag. With nothing selected, svgshade takes the circles and lines of the
document's ``svgshade`` layer. Coordinates are the document's root user units.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import tempfile
from copy import deepcopy

import inkex

SHADING_ID = "svgshade-shading"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
GROUPMODE = f"{{{INKSCAPE_NS}}}groupmode"
LABEL = f"{{{INKSCAPE_NS}}}label"
MARKS_LAYER = "svgshade"
INVISIBLE_LAYER = "invisible"
MARKING_NOT_CONCAVE = "svgshade: a marking is shaded as a plain shade is: tick Concave or Marking, not both"
NOT_FOUND = (
    "svgshade is not on PATH: put its folder there (.venv/bin of svgshade's checkout, after make demo), "
    "then restart Inkscape"
)
_LOOK = ("fill", "fill-opacity")
#: Elements whose own outline is a click's area (a group or clone stands for its box's centre).
_SHAPES = frozenset({"path", "circle", "ellipse", "rect", "polygon", "polyline"})
#: How long one run may take, in seconds.
TIMEOUT = 600
#: Where an error goes instead of Inkscape's message box (a batch run), when set.
ERRORS_ENV = "SVGSHADE_INKSCAPE_ERRORS"


class ShadeExtension(inkex.EffectExtension):  # type: ignore[misc]  # inkex is read as untyped
    """Both menu entries: ``--mode shade`` (one drawing) or ``--mode animation`` (layer frames)."""

    def add_arguments(self, pars):
        pars.add_argument("--tab", default="light")
        pars.add_argument("--mode", default="shade", choices=["shade", "animation"])
        pars.add_argument("--light", default="sun", choices=["sun", "point"])
        for prefix, (azimuth, elevation) in (("", (135.0, 40.0)), ("last_", (135.0, 20.0))):
            pars.add_argument(f"--{prefix}azimuth", type=float, default=azimuth)
            pars.add_argument(f"--{prefix}elevation", type=float, default=elevation)
            pars.add_argument(f"--{prefix}x", type=float, default=0.0)
            pars.add_argument(f"--{prefix}y", type=float, default=0.0)
            pars.add_argument(f"--{prefix}z", type=float, default=100.0)
        pars.add_argument("--keyframes", type=inkex.Boolean, default=False)
        pars.add_argument("--fill", type=inkex.Boolean, default=False)
        pars.add_argument("--fill_azimuth", type=float, default=45.0)
        pars.add_argument("--fill_elevation", type=float, default=30.0)
        pars.add_argument("--color", type=_colour, default=_colour("#1d1a3a"))
        pars.add_argument("--opacity", type=float, default=0.4)
        pars.add_argument("--concave", type=inkex.Boolean, default=False)
        pars.add_argument("--marking", type=inkex.Boolean, default=False)
        pars.add_argument("--creases", type=inkex.Boolean, default=False)
        pars.add_argument("--parts", type=inkex.Boolean, default=False)
        pars.add_argument("--tones", default="shadow")
        pars.add_argument("--paint", default="palette", choices=["palette", "overlay"])
        pars.add_argument("--palette", default="")
        pars.add_argument("--trace", type=inkex.Boolean, default=False)
        pars.add_argument("--cast_shadows", type=inkex.Boolean, default=False)

    def effect(self):
        try:
            self._effect()
        except inkex.AbortExtension as error:
            errors = os.environ.get(ERRORS_ENV)
            if not errors:
                raise
            # Inkscape runs an extension in the extension's folder: a relative name is the
            # user's, from the folder the command was given in (the shell's PWD).
            errors = os.path.join(os.environ.get("PWD", ""), errors)
            try:  # appended, one line: a batch script may shade many documents and read them after
                with open(errors, "a", encoding="utf-8") as file:
                    file.write(f"{error}\n")
            except OSError as exc:
                raise inkex.AbortExtension(f"{error} (and cannot write to {ERRORS_ENV}: {exc})") from None

    def _effect(self):
        command = shutil.which("svgshade")
        if command is None:
            raise inkex.AbortExtension(NOT_FOUND)
        with tempfile.TemporaryDirectory(prefix="svgshade-inkscape-") as folder:
            source = os.path.join(folder, "document.svg")
            if self.options.mode == "shade":
                clicks, drags = self._clicks()
                _without(self.document, drags).write(source)  # a drag is a gesture, not ink
                written = self._shade(command, source, folder, clicks)
            else:
                self.document.write(source)
                written = self._animation(command, source, folder)
            self._take_shading_from(inkex.load_svg(written).getroot())

    # ------------------------------------------------------------------ one drawing

    def _shade(self, command, source, folder, clicks):
        output = os.path.join(folder, "shaded.svg")
        self._run([command, "shade", source, "-o", output, *self._light(""), *self._look(), *clicks], source)
        return output

    def _clicks(self):
        """The command line's clicks: ``--seed`` (or ``--concave-seed``, or ``--marking``) for
        each selected object's centre, ``--shadow`` for each selected line, and the ids of those
        lines. Nothing when nothing is selected: svgshade then takes the svgshade layer's marks."""
        args, drags = [], []
        if self.options.concave and self.options.marking:
            raise inkex.AbortExtension(MARKING_NOT_CONCAVE)
        seed = "--concave-seed" if self.options.concave else "--marking" if self.options.marking else "--seed"
        # Measured on a copy: reading transforms through inkex can rewrite them in place
        # (translate(0,-752.36218) came back as translate(0, -752.362)).
        scratch = deepcopy(self.document).getroot()
        for selected in self.svg.selection.values():
            element = scratch.getElementById(selected.get("id"))
            if element is None:
                continue
            ends = _line_ends(element)
            if ends is not None:
                (x1, y1), (x2, y2) = ends
                args += ["--shadow", f"{x1:.6g},{y1:.6g}:{x2:.6g},{y2:.6g}"]
                drags.append(element.get("id"))
                continue
            if element.TAG in _SHAPES and element.get("id"):
                # The area the shape paints or encloses: its box's centre could fall on a
                # detail (a button on a body) or outside it (a crescent).
                args += [seed, f"id:{element.get('id')}"]
                continue
            parent = element.getparent()
            box = element.bounding_box(parent.composed_transform() if isinstance(parent, inkex.BaseElement) else None)
            if box is not None:
                args += [seed, f"{box.center_x:.6g},{box.center_y:.6g}"]
        return args, drags

    # ------------------------------------------------------------------ layer frames

    def _animation(self, command, source, folder):
        job = os.path.join(folder, "job.yaml")
        frames = max(_frame_count(self.svg), 1)
        first = self._light_yaml("")
        moving = self.options.keyframes and frames > 1
        keys = [f"{{frame: 1, {first}}}", f"{{frame: {frames}, {self._light_yaml('last_')}}}"]

        def track(indent):  # the key light: one light, or its keyframes indented under it
            return "keyframes:\n" + "".join(f"{' ' * indent}- {k}\n" for k in keys) if moving else first + "\n"

        # No shades listed: the marks drawn in the svgshade layer are the clicks.
        text = "frames: {layers: document.svg}\noutput: out\n"
        if self.options.fill:  # two key lights: the key's track, and the fill's one sun on every frame
            fill = f"sun: {{azimuth: {self.options.fill_azimuth:g}, elevation: {self.options.fill_elevation:g}}}"
            text += f"lights:\n  - {track(6)}  - {fill}\n"
        else:
            text += f"light:\n  {track(4)}"
        color = self.options.color.to_rgb()
        if self.options.cast_shadows:
            text += "cast_shadows: true\n"
        palette = self._palette_file()
        overlay = self.options.paint == "overlay" and not palette
        if overlay:
            text += "palette: false\n"
        elif palette:  # beside the document, not the job: absolute
            text += f"palette: {json.dumps(os.path.abspath(palette))}\n"
        with open(job, "w", encoding="utf-8") as handle:
            handle.write(text)
        self._run([command, "run", job, "--quiet"], source)
        written = os.path.join(folder, "out", "document.svg")
        if overlay:
            self._paint(written, str(color), self.options.opacity)
        return written

    def _paint(self, written, color, opacity):
        """A job's shades take their look from the job, and shades clicked with marks have
        none there: the dialog's colour and opacity are set on them here."""
        document = inkex.load_svg(written)
        for path in document.getroot().iter("{http://www.w3.org/2000/svg}path"):
            if path.get("class") == "svgshade-shade":
                kept = [p for p in (path.get("style") or "").split(";") if p.split(":")[0].strip() not in _LOOK]
                path.set("style", ";".join([f"fill:{color}", f"fill-opacity:{opacity:g}", *kept]))
        document.write(written)

    # ------------------------------------------------------------------ shared

    def _palette_file(self):
        """The palette file the dialog names, or "" for none."""
        return self.options.palette.strip()

    def _light(self, prefix):
        """The command line's lights: the key light, and the fill light when asked for (a
        second key sun: every shade is where neither reaches)."""
        o = self.options
        fill = ["--sun", f"{o.fill_azimuth:g},{o.fill_elevation:g}"] if o.fill else []
        if o.light == "sun":
            return ["--sun", f"{getattr(o, prefix + 'azimuth'):g},{getattr(o, prefix + 'elevation'):g}", *fill]
        return ["--light", ",".join(f"{getattr(o, prefix + k):g}" for k in "xyz"), *fill]

    def _light_yaml(self, prefix):
        o = self.options
        if o.light == "sun":
            return (
                f"sun: {{azimuth: {getattr(o, prefix + 'azimuth'):g}, elevation: {getattr(o, prefix + 'elevation'):g}}}"
            )
        return "point: [" + ", ".join(f"{float(getattr(o, prefix + k))!r}" for k in "xyz") + "]"

    def _look(self):
        """The look options of the command line: paint, and tones, palette, trace lines and
        cast shadows."""
        look = ["--color", str(self.options.color.to_rgb()), "--opacity", f"{self.options.opacity:g}"]
        look += ["--paint", self.options.paint]  # a colour given asks for the overlay, unless this says
        if self.options.tones != "shadow":
            look += ["--tones", self.options.tones]
        if self._palette_file():
            look += ["--palette", self._palette_file()]
        if self.options.trace:
            look += ["--trace"]
        if self.options.cast_shadows:
            look += ["--cast-shadows"]
        if self.options.creases:
            look += ["--creases"]
        if self.options.parts:
            look += ["--parts"]
        return look

    def _run(self, args, source):
        try:
            done = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT, check=False)
        except OSError as exc:
            raise inkex.AbortExtension(f"cannot run svgshade: {exc}") from None
        except subprocess.TimeoutExpired:
            raise inkex.AbortExtension(f"svgshade took over {TIMEOUT} s") from None
        if done.returncode != 0:
            lines = [line for line in done.stderr.splitlines() if line.strip()] or [
                f"svgshade exited {done.returncode}"
            ]
            name = self.svg.get("sodipodi:docname") or "the document"
            raise inkex.AbortExtension("\n".join(line.replace(source, name) for line in lines))

    def _take_shading_from(self, written):
        """Put the Shading layers svgshade wrote where they go, replacing earlier ones."""
        for old in [e for e in self.svg.iter() if _is_shading_layer(e)]:
            old.getparent().remove(old)
        for layer in [e for e in written.iter() if _is_shading_layer(e)]:
            parent = layer.getparent()
            parent_id = parent.get("id") if parent is not written else None
            target = self.svg if parent_id is None else self.svg.getElementById(parent_id)
            if target is None:
                raise inkex.AbortExtension(f"svgshade wrote a layer into '{parent_id}', which the document lacks")
            target.append(layer)


def _is_shading_layer(element):
    """Whether an element is a Shading layer svgshade wrote (svgshade.io.layers.is_shading_layer:
    its marker, or exactly its id and label as written before the marker). A user's element
    whose id merely begins the same is the user's, and is kept."""
    if element.get("data-svgshade") == "shading":
        return True
    return (
        re.fullmatch(SHADING_ID + r"(-[0-9]+)?", str(element.get("id") or "")) is not None
        and element.get(GROUPMODE) == "layer"
        and element.get(LABEL) == "Shading"
    )


def _without(document, ids):
    """A copy of ``document`` without the elements of these ids (or the document itself)."""
    if not ids:
        return document
    copy = deepcopy(document)
    for element_id in ids:
        found = copy.getroot().getElementById(element_id)
        if found is not None:
            found.getparent().remove(found)
    return copy


def _colour(text):
    """A colour parameter as Inkscape passes it (an RGBA integer, in decimal or ``0x`` hex)
    or as a person types it (``#1d1a3a``)."""
    text = str(text).strip()
    if text.isdigit():
        return inkex.Color(int(text))
    if text.lower().startswith("0x"):
        return inkex.Color(int(text, 16))
    return inkex.Color(text)


def _line_ends(element):
    """The two ends of a selected line (a ``<line>``, or a path of two points), in the
    document's user units, or ``None``."""
    if isinstance(element, inkex.Line):
        points = [(float(element.get(f"x{i}") or 0), float(element.get(f"y{i}") or 0)) for i in (1, 2)]
    elif isinstance(element, inkex.PathElement):
        points = list(element.path.to_absolute().end_points)
        if len(points) != 2:
            return None
    else:
        return None
    transform = element.composed_transform()
    placed = [transform.apply_to_point(p) for p in points]
    return tuple((float(p.x), float(p.y)) for p in placed)


def _frame_count(root):
    """How many frame layers ``svgshade run`` will find (as its frames module counts them)."""

    def frames_in(parent):
        found = []
        for child in parent:
            if child.get("{http://www.inkscape.org/namespaces/inkscape}groupmode") != "layer":
                continue
            label = (child.get("{http://www.inkscape.org/namespaces/inkscape}label") or "").strip().casefold()
            if label not in (MARKS_LAYER, INVISIBLE_LAYER):
                found.append(child)
        return found

    top = frames_in(root)
    if len(top) == 1:
        inner = frames_in(top[0])
        if inner and all(c in inner or not isinstance(c.tag, str) for c in top[0]):
            return len(inner)
    return len(top)


if __name__ == "__main__":
    ShadeExtension().run()
