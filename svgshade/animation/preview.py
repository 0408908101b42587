"""See it: the light preview sphere (the paper's Figure 2), PNG renders, contact sheets, GIFs.

The sphere is a disc drawn and shaded by the engine itself, so what it shows
is exactly what the light will do to a round shape. Rasterising is resvg's
(through :mod:`svgshade.io.render`); labels are drawn with Pillow's own font.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree
from PIL import Image, ImageDraw, ImageFont

from ..drawing import Drawing
from ..errors import InputError
from ..geometry.catalog import MAP_COLOUR, AreaEntry, map_document, map_text_size
from ..io.budget import DEFAULT_LIMITS, Limits
from ..io.files import atomic_write, resolved
from ..io.layers import SHADING_LAYER_ID, detach
from ..io.namespaces import SVG_NS
from ..io.reader import drawing_from_tree
from ..io.render import render
from ..io.safexml import parse_svg_bytes, read_limited
from ..io.writer import add_shading_layer, output_tree
from ..light import Light, PointLight, Sun
from ..paint import Paint
from ..shading.engine import Shade, build_shade
from .report import REPORT_NAME, Review, read_report

SPHERE_FILL = "#f2efe8"
SPHERE_INK = "#1e1b2e"
SPHERE_PAINT = Paint("#2b2f66", 0.55)
MARK_COLOUR = "#f0a020"
LOST_COLOUR = (220, 40, 40)
CHECK_COLOUR = (235, 150, 0)  # amber
#: How a contact sheet marks a frame: the colour of its label and frame, and the word.
REVIEW_MARKS: dict[Review, tuple[tuple[int, int, int], str]] = {
    Review.OK: ((40, 40, 40), ""),
    Review.CHECK: (CHECK_COLOUR, "  CHECK"),
    Review.LOST: (LOST_COLOUR, "  LOST"),
}
SPHERE_DECIMALS = 4


@dataclass(frozen=True, eq=False)
class Sphere:
    """One preview sphere: its light, its shade, and its SVG (centred at the origin)."""

    light: Light
    shade: Shade
    document: etree._ElementTree


def _disc_svg(radius: float, stroke: float) -> bytes:
    span = radius * 1.6
    return (
        f'<svg xmlns="{SVG_NS}" viewBox="{-span:g} {-span:g} {2 * span:g} {2 * span:g}" '
        f'width="{2 * span:g}" height="{2 * span:g}">'
        f'<circle cx="0" cy="0" r="{radius:g}" fill="{SPHERE_FILL}" stroke="{SPHERE_INK}" '
        f'stroke-width="{stroke:g}"/></svg>'
    ).encode()


def _marker(light: Light, radius: float, stroke: float, number: int = 1) -> etree._Element:
    """Where the light comes from: a dot outside the rim on its azimuth, and a ray to the disc
    (``number``: which of the sphere's lights, from 1)."""
    g = etree.Element(f"{{{SVG_NS}}}g", id="svgshade-light-mark" + (f"-{number}" if number > 1 else ""))
    if isinstance(light, Sun):
        toward = -light.direction
        reach = 1.35 + 0.2 * math.cos(math.radians(light.elevation))
    else:
        v = np.array([light.x, light.y])
        dist = float(np.hypot(*v))
        toward = v / dist if dist > 0 else np.zeros(2)
        reach = 1.35 + 0.2 * min(dist / (radius * 4), 1.0)
    if not np.any(toward):  # straight in front: a ring around the whole disc
        ring = {"r": f"{radius * 1.25:g}", "fill": "none", "stroke": MARK_COLOUR, "stroke-width": f"{stroke:g}"}
        etree.SubElement(g, f"{{{SVG_NS}}}circle", ring)
        return g
    x, y = toward * radius * reach
    x0, y0 = toward * radius * 1.08
    ray = {
        "x1": f"{x:.3f}",
        "y1": f"{y:.3f}",
        "x2": f"{x0:.3f}",
        "y2": f"{y0:.3f}",
        "stroke": MARK_COLOUR,
        "stroke-width": f"{stroke:g}",
        "stroke-linecap": "round",
    }
    etree.SubElement(g, f"{{{SVG_NS}}}line", ray)
    etree.SubElement(g, f"{{{SVG_NS}}}circle", cx=f"{x:.3f}", cy=f"{y:.3f}", r=f"{radius * 0.09:g}", fill=MARK_COLOUR)
    return g


def light_sphere(
    light: Light, radius: float = 50.0, at: Sequence[float] = (0.0, 0.0), other_keys: Sequence[Light] = ()
) -> Sphere:
    """The preview sphere for ``light``: a disc of ``radius`` shaded by the engine, under
    ``other_keys`` too (further key lights: the shade is where none reaches), each light
    marked.

    A point light is taken in the drawing's units with the disc centred at
    ``at``, so the preview shows the light as a drawing there would see it.
    """
    if not (math.isfinite(radius) and radius > 0):
        raise InputError(f"a sphere's radius must be a positive number, got {radius}")
    local, *others = (_local(each, at) for each in (light, *other_keys))
    stroke = radius / 25.0
    tree = parse_svg_bytes(_disc_svg(radius, stroke), "preview sphere")
    drawing = drawing_from_tree(tree)
    shade = build_shade(drawing, local, (0.0, 0.0), name="sphere", other_keys=others)
    document = output_tree(drawing.document)
    add_shading_layer(document.getroot(), [shade], SPHERE_PAINT, SPHERE_DECIMALS, SHADING_LAYER_ID)
    for number, each in enumerate((local, *others), start=1):
        document.getroot().append(_marker(each, radius, stroke, number))
    return Sphere(light, shade, document)


def _local(light: Light, at: Sequence[float]) -> Light:
    """``light`` as a sphere centred at ``at`` sees it (a sun is the same everywhere)."""
    return PointLight(light.x - at[0], light.y - at[1], light.z) if isinstance(light, PointLight) else light


def sphere_row(spheres: Sequence[Sphere]) -> etree._ElementTree:
    """Several spheres side by side in one SVG, in order."""
    if not spheres:
        raise InputError("no lights to preview")
    boxes = [[float(v) for v in s.document.getroot().get("viewBox", "").split()] for s in spheres]
    width = sum(b[2] for b in boxes)
    height = max(b[3] for b in boxes)
    root = etree.Element(
        f"{{{SVG_NS}}}svg",
        nsmap={None: SVG_NS},
        viewBox=f"0 0 {width:g} {height:g}",
        width=f"{width:g}",
        height=f"{height:g}",
    )
    x = 0.0
    for sphere, (bx, by, bw, bh) in zip(spheres, boxes, strict=True):
        g = etree.SubElement(root, f"{{{SVG_NS}}}g", transform=f"translate({x - bx:g},{-by + (height - bh) / 2:g})")
        for child in sphere.document.getroot():
            g.append(etree.fromstring(etree.tostring(child)))
        x += bw
    return etree.ElementTree(root)


def to_png_bytes(image: Image.Image) -> bytes:
    buffer = io.BytesIO()
    # zlib's default level, not Pillow's optimize (level 9 and a search): a render writes many
    # frames, and the search costs far more time than the few bytes it saves.
    image.save(buffer, format="PNG")
    return buffer.getvalue()


def render_image(document: etree._ElementTree, width: int, source: str | Path | None = None) -> Image.Image:
    """An RGB image of ``document`` on white, ``width`` pixels wide (``source`` names it in errors)."""
    rgba = Image.fromarray(render(document, width, None if source is None else str(source)))
    canvas = Image.new("RGBA", rgba.size, "white")
    canvas.alpha_composite(rgba)
    return canvas.convert("RGB")


def save_document_or_png(document: etree._ElementTree, path: Path, width: int) -> Path:
    """Write ``document`` as SVG, or rendered as PNG, by the file's suffix."""
    suffix = path.suffix.lower()
    if suffix == ".svg":
        return atomic_write(path, etree.tostring(document, xml_declaration=True, encoding="UTF-8"))
    if suffix == ".png":
        return atomic_write(path, to_png_bytes(render_image(document, width)))
    raise InputError("the output must end in .svg or .png", path)


def _font(size: int) -> ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def contact_sheet(
    images: Sequence[Image.Image], labels: Sequence[str], reviews: Sequence[Review], columns: int | None = None
) -> Image.Image:
    """Frames in a grid, each labelled; frames with a lost shade framed in red and marked
    LOST, frames with an uncertain one framed in amber and marked CHECK."""
    if not images:
        raise InputError("no frames for a contact sheet")
    columns = columns or min(len(images), max(1, math.ceil(math.sqrt(len(images) * 1.5))))
    cell_w = max(im.width for im in images)
    cell_h = max(im.height for im in images)
    label_h = max(14, cell_w // 12)
    pad = 6
    rows = math.ceil(len(images) / columns)
    sheet = Image.new("RGB", (columns * (cell_w + pad) + pad, rows * (cell_h + label_h + pad) + pad), "white")
    draw = ImageDraw.Draw(sheet)
    font = _font(max(10, label_h - 4))
    for i, (image, label, review) in enumerate(zip(images, labels, reviews, strict=True)):
        x = pad + (i % columns) * (cell_w + pad)
        y = pad + (i // columns) * (cell_h + label_h + pad)
        sheet.paste(image, (x, y + label_h))
        colour, word = REVIEW_MARKS[review]
        draw.text((x + 2, y), label + word, fill=colour, font=font)
        if review is not Review.OK:
            for k in range(3):
                draw.rectangle(
                    (x - k, y + label_h - k, x + image.width - 1 + k, y + label_h + image.height - 1 + k),
                    outline=colour,
                )
    return sheet


def animated(images: Sequence[Image.Image], path: Path, fps: float, inputs: Sequence[str | Path] = ()) -> Path:
    """An animated GIF (``.gif``) or APNG (``.png``) of the frames at ``fps`` frames a
    second, never written over one of ``inputs``."""
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".png", ".apng"):
        raise InputError("an animation must end in .gif or .png (APNG)", path)
    return atomic_write(path, animation_bytes(images, fps, gif=suffix == ".gif"), inputs)


def animation_bytes(images: Sequence[Image.Image], fps: float, *, gif: bool = True) -> bytes:
    """The frames as an animated GIF (or, unless ``gif``, an APNG) at ``fps`` frames a second."""
    if not images:
        raise InputError("no frames to animate")
    if not (math.isfinite(fps) and fps > 0):
        raise InputError(f"frames a second must be a positive number, got {fps}")
    buffer = io.BytesIO()
    duration = max(round(1000.0 / fps), 10)
    first, rest = images[0], list(images[1:])
    if gif:
        first.save(buffer, format="GIF", save_all=True, append_images=rest, duration=duration, loop=0, disposal=2)
    else:
        first.save(buffer, format="PNG", save_all=True, append_images=rest, duration=duration, loop=0)
    return buffer.getvalue()


def review_flags(paths: Sequence[Path]) -> list[Review]:
    """What each shaded frame asks for (a lost or an uncertain shade or shadow), from the
    report.json beside it; OK for a file no report names."""
    reports: dict[Path, dict[str, Review]] = {}
    flags = []
    for path in paths:
        folder = resolved(path).parent
        if folder not in reports:
            report = folder / REPORT_NAME
            frames = read_report(report).frames if report.is_file() else ()
            reports[folder] = {Path(frame.output).name: frame.review for frame in frames}
        flags.append(reports[folder].get(path.name, Review.OK))
    return flags


def render_files(paths: Sequence[Path], width: int, limits: Limits = DEFAULT_LIMITS) -> list[Image.Image]:
    """Each SVG rendered ``width`` pixels wide (read through the safe parser)."""
    return [render_image(parse_svg_bytes(read_limited(p, limits.file_bytes), p), width, p) for p in paths]


#: What ``svgshade run --preview`` writes beside a job's frames.
CONTACT_SHEET_NAME = "contact-sheet.png"
ANIMATION_NAME = "preview.gif"


def preview_files(
    documents: Sequence[etree._ElementTree],
    labels: Sequence[str],
    reviews: Sequence[Review],
    folder: Path,
    width: int = 240,
    fps: float = 12.0,
) -> dict[Path, bytes]:
    """The contact sheet and the animated GIF of shaded frames, to be written into
    ``folder``: each file's path and bytes."""
    images = [render_image(d, width) for d in documents]
    return {
        folder / CONTACT_SHEET_NAME: to_png_bytes(contact_sheet(images, labels, reviews)),
        folder / ANIMATION_NAME: animation_bytes(images, fps),
    }


def area_map_image(drawing: Drawing, entries: Sequence[AreaEntry], width: int) -> Image.Image:
    """The map of areas as an image: outlines rendered with the drawing, numbers drawn
    with Pillow's own font (a renderer's text would need fonts on the machine)."""
    document = map_document(drawing, entries)
    for text in list(document.getroot().iter(f"{{{SVG_NS}}}text")):
        detach(text)
    image = render_image(document, width)
    x0, y0, w, _ = drawing.viewbox
    scale = width / w
    draw = ImageDraw.Draw(image)
    font = _font(max(10, round(map_text_size(drawing) * scale)))
    for entry in entries:
        at = ((entry.point[0] - x0) * scale, (entry.point[1] - y0) * scale)
        draw.text(at, str(entry.number), fill=MAP_COLOUR, font=font, anchor="mm", stroke_width=2, stroke_fill="white")
    return image
