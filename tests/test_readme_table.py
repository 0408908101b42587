"""The documentation's bad-input table (docs/bad-input.md), run row by row: each row's exit
code and message are true."""

import gzip
import re
from pathlib import Path

import pytest

#: The page of the documentation that holds the table.
README = Path(__file__).resolve().parent.parent / "docs" / "bad-input.md"
DISC = '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="4"/>'


def svg(body, head='viewBox="0 0 200 200"'):
    return f'<svg xmlns="http://www.w3.org/2000/svg" {head}>{body}</svg>'


SHADE = ["shade", "in.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"]
JOB = (
    "frames: f_*.svg\noutput: out\nlight: {sun: {azimuth: 0, elevation: 45}}\nshades: [{name: "
    "s, seeds: [{frame: 1, at: [100, 100]}]}]\n"
)
GAPPED_RING = '<path d="M159.998,100.9 A60,60 0 1 1 159.998,99.1" fill="none" stroke="#000" stroke-width="2"/>'


def use_bomb(prefix: str) -> str:
    """Six levels of groups, each cloning the one below ten times through hrefs that begin
    with ``prefix`` (svgelements drops the first character of an href, whatever it is)."""
    levels = "".join(
        f'<g id="g{k}">' + f'<use href="{prefix}{"p" if k == 0 else f"g{k - 1}"}"/>' * 10 + "</g>" for k in range(6)
    )
    return svg(
        '<defs><path id="p" d="M0,0 ' + "L1,1 " * 2000 + '"/>' + levels + f'</defs><use href="{prefix}g5"/>' + DISC
    )


CASES = {
    "malformed XML": ({"in.svg": svg(DISC).replace("/>", ">\n", 1)}, SHADE),
    "a root that is not svg": ({"in.svg": "<html><body/></html>"}, SHADE),
    "an empty file": ({"in.svg": ""}, SHADE),
    "binary data": ({"in.svg": b"\x89PNG\r\n\x1a\n\x00\x00"}, SHADE),
    "an internal XML entity": ({"in.svg": '<!DOCTYPE svg [<!ENTITY e "x">]>' + svg("&e;")}, SHADE),
    "an external XML entity": (
        {"in.svg": '<!DOCTYPE svg [<!ENTITY e SYSTEM "file:///etc/passwd">]>' + svg("<text>&e;</text>")},
        SHADE,
    ),
    "an entity bomb": (
        {
            "in.svg": '<!DOCTYPE svg [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;">]>'
            + svg("<text>&c;</text>")
        },
        SHADE,
    ),
    "a file over the size limit": ({"in.svg": svg(DISC)}, [*SHADE, "--max-bytes", "100"]),
    "elements nested deeper than 256": ({"in.svg": svg("<g>" * 300 + DISC + "</g>" * 300)}, SHADE),
    "NaN or infinite coordinates": ({"in.svg": svg(DISC + '<circle cx="NaN" cy="1" r="2"/>')}, SHADE),
    "huge coordinates": ({"in.svg": svg(DISC + '<path d="M1e300,0 L0,1e300" stroke="#000"/>')}, SHADE),
    "a zero or broken viewBox": ({"in.svg": svg(DISC, 'viewBox="0 0 0 0" width="0" height="0"')}, SHADE),
    "a use that refers to itself": ({"in.svg": svg('<g id="a"><use href="#a"/></g>' + DISC)}, SHADE),
    "a use bomb (a small file cloning millions of points)": ({"in.svg": use_bomb("#")}, SHADE),
    "a click on the background": ({"in.svg": svg(DISC)}, [*SHADE[:-1], "5,5"]),
    "a click in an area that leaks through a gap": (
        {
            "in.svg": svg(
                '<path d="M159.998,100.9 A60,60 0 1 1 159.998,99.1" fill="none" stroke="#000" stroke-width="2"/>'
            )
        },
        SHADE,
    ),
    "a gzip bomb (.svgz)": (
        {"in.svgz": gzip.compress(b"<svg>" + b" " * 2_000_000 + b"</svg>")},
        ["shade", "in.svgz", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--max-bytes", "1000000"],
    ),
    "an area number past the last": ({"in.svg": svg(DISC)}, [*SHADE[:-1], "area:9"]),
    "a click in an open area": (
        {"in.svg": svg('<path d="M40,100 A60,60 0 1 1 100,160" fill="none" stroke="#000" stroke-width="2"/>')},
        SHADE,
    ),
    "a click on a line": ({"in.svg": svg(DISC)}, [*SHADE[:-1], "160,100"]),
    "a click on a glaze where it runs past the paint under it": (
        {
            "in.svg": svg(
                '<rect x="20" y="20" width="80" height="80" fill="#fc8"/>'
                '<circle cx="100" cy="100" r="50" fill="#8cf" fill-opacity="0.5"/>'
            )
        },
        [*SHADE[:-1], "130,130"],
    ),
    "a missing file": ({}, SHADE),
    "the output equal to the input": (
        {"in.svg": svg(DISC)},
        ["shade", "in.svg", "-o", "in.svg", "--sun", "0,45", "--seed", "100,100"],
    ),
    "a bad option value": ({"in.svg": svg(DISC)}, [*SHADE[:5], "0,nope", *SHADE[6:]]),
    "a job file's mistakes": (
        {
            "f_1.svg": svg(DISC),
            "job.yaml": "frames: f_*.svg\noutput: out\nlight:\n  sun: {azimuth: 0, elevation: 95}\n",
        },
        ["run", "job.yaml"],
    ),
    "a job with an unknown key": ({"f_1.svg": svg(DISC), "job.yaml": JOB + "colour: red\n"}, ["run", "job.yaml"]),
    "YAML aliases in a job": ({"f_1.svg": svg(DISC), "job.yaml": "x: &a [1]\n" + JOB + "y: *a\n"}, ["run", "job.yaml"]),
    "a click for a frame that does not exist": (
        {"f_1.svg": svg(DISC), "f_2.svg": svg(DISC), "job.yaml": JOB.replace("frame: 1", "frame: 9")},
        ["run", "job.yaml"],
    ),
    "an unreadable frame": ({"f_1.svg": svg(DISC), "f_2.svg": "<svg", "job.yaml": JOB}, ["run", "job.yaml"]),
    "degenerate shapes (zero length or area, repeated points)": (
        {
            "in.svg": svg(
                DISC + '<path d="M10,10 L10,10" stroke="#000"/><rect x="5" y="5" width="0" '
                'height="9"/><polygon points="30,30 30,30 30,30"/><circle r="0"/>'
            )
        },
        SHADE,
    ),
    "a device (or FIFO) instead of a file": (
        {},
        ["shade", "/dev/zero", "-o", "out.svg", "--sun", "0,45", "--seed", "1,1"],
    ),
    "a use bomb through hrefs without #": ({"in.svg": use_bomb("x")}, SHADE),
    "a data: image cloned a hundred times": (
        {
            "in.svg": svg(
                '<defs><image id="i" href="data:image/png;base64,'
                + "A" * 1_000_000
                + '"/></defs>'
                + '<use href="#i"/>' * 100
                + DISC
            )
        },
        [*SHADE, "--max-bytes", "2000000"],
    ),
    "too many CSS rules": ({"in.svg": svg("<style>" + ".a{fill:red}" * 10_001 + "</style>" + DISC)}, SHADE),
    "an output name too long": ({"in.svg": svg(DISC)}, [*SHADE[:3], "n" * 260 + ".svg", *SHADE[4:]]),
    "a job that would write outside its folder": (
        {"f_1.svg": svg(DISC), "job.yaml": JOB.replace("output: out", "output: ../out")},
        ["run", "job.yaml"],
    ),
    "a job frame not named *.svg": (
        {"authorized_keys": svg(DISC), "job.yaml": JOB.replace("frames: f_*.svg", "frames: [authorized_keys]")},
        ["run", "job.yaml"],
    ),
    "a key given twice in a job": ({"f_1.svg": svg(DISC), "job.yaml": JOB + "output: else\n"}, ["run", "job.yaml"]),
    "a 5000-digit number in a job": (
        {"f_1.svg": svg(DISC), "job.yaml": JOB + "close_gaps: " + "9" * 5000 + "\n"},
        ["run", "job.yaml"],
    ),
    "a render over the pixel limit": (
        {"in.svg": '<svg xmlns="http://www.w3.org/2000/svg" width="1" height="100000"/>'},
        ["render", "in.svg", "--png", "--width", "8192"],
    ),
    "an arc whose radii are too small to reach": (
        {"in.svg": svg('<path d="M40,100 A1e-300,1e-300 0 1 1 160,100 Z" fill="#ffe" stroke="#000"/>')},
        [*SHADE[:-1], "100,80"],
    ),
    "path data with an error in it (`M10 10 h`, `L20`, a stray letter, a number too large for a double: `1e999`)": (
        {
            "in.svg": svg(
                '<path d="M40,100 A60,60 0 1 1 160,100 A60,60 0 1 1 40,100 Z M100,100 h" fill="#ffe" stroke="#000"/>'
                '<path d="M10,10 A1e999,5 0 0 1 30,30" fill="#000"/>'
            )
        },
        [*SHADE[:-1], "100,80"],
    ),
    "a transform with an error in it (`rotate(a)`, `matrix(1 0 0)`, `scale(1e999)`)": (
        {
            "in.svg": svg(
                '<g transform="rotate(a)"><circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000"/></g>'
                '<rect x="5" y="5" width="9" height="9" transform="scale(1e999)"/>'
            )
        },
        [*SHADE[:-1], "100,80"],
    ),
    "a self-intersecting outline": (
        {"in.svg": svg('<path d="M40,40 L160,160 L160,40 L40,160 Z" fill="#fc9" stroke="#000" stroke-width="2"/>')},
        [*SHADE[:-1], "60,100"],
    ),
    # Issue 24's third round of hostile input.
    "a limit that is not a whole number": ({"in.svg": svg(DISC)}, [*SHADE, "--limit", "points=inf"]),
    "an area number of 5000 digits": ({"in.svg": svg(DISC)}, [*SHADE[:-1], "area:" + "9" * 5000]),
    "a folder instead of a file": ({}, ["shade", ".", *SHADE[2:]]),
    "a colour with a trailing newline": ({"in.svg": svg(DISC)}, [*SHADE, "--color", "#123456\n"]),
    "a sweep of over 10,000 lights": (
        {"f_1.svg": svg(DISC), "job.yaml": JOB},
        ["sweep", "job.yaml", "-o", "lights", "--azimuth", "0:360:0.001", "--elevation", "45"],
    ),
    "a job of over 10,000 named lights": (
        {
            "f_1.svg": svg(DISC),
            "job.yaml": JOB
            + "variations:\n"
            + "".join(f"  - {{name: l{i}, sun: {{azimuth: 0, elevation: 45}}}}\n" for i in range(10_001)),
        },
        ["sweep", "job.yaml", "-o", "lights"],
    ),
    "a job of more frames than the limit": (
        {
            "f.svg": svg(DISC),
            "job.yaml": JOB.replace("frames: f_*.svg", "frames: [" + ", ".join(["f.svg"] * 1001) + "]"),
        },
        ["run", "job.yaml"],
    ),
    "a hostile report.json from an earlier run": (
        {"f_1.svg": svg(DISC), "job.yaml": JOB, "out/report.json": "[" * 20_000 + "]" * 20_000},
        ["run", "job.yaml"],
    ),
    "a filter of a billion octaves, rendered": (
        {
            "in.svg": svg(
                '<filter id="f"><feTurbulence baseFrequency="0.05" numOctaves="1000000000"/></filter>'
                '<rect width="200" height="200" filter="url(#f)"/>' + DISC
            )
        },
        ["render", "in.svg", "--png", "-o", "png"],
    ),
}


def table_rows():
    block = README.read_text().split("<!-- bad-input-table -->")[1].split("<!-- end -->")[0]
    rows = []
    for line in block.strip().splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        rows.append((cells[0], int(cells[1]), cells[2]))
    return rows


def test_every_row_has_a_case_and_every_case_a_row():
    assert {r[0] for r in table_rows()} == set(CASES)


@pytest.mark.parametrize(("name", "code", "says"), table_rows(), ids=[r[0] for r in table_rows()])
def test_the_table_is_true(tmp_path, monkeypatch, run, name, code, says):
    files, args = CASES[name]
    for file, text in files.items():
        (tmp_path / file).parent.mkdir(exist_ok=True)
        (tmp_path / file).write_bytes(text if isinstance(text, bytes) else text.encode())
    monkeypatch.chdir(tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    status, _out, err = run(*args)
    assert status == code, err
    assert "Traceback" not in err
    quoted = re.findall(r"`([^`]*)`", says)
    for fragment in quoted:
        for piece in fragment.split("..."):
            assert piece.strip() in err, (piece, err)
    if code != 0:
        assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
        if code == 1:
            assert all(line.startswith("svgshade: error: ") for line in err.strip().splitlines())
