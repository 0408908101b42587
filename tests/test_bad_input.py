"""Bad input: one clear line naming the file and place, a non-zero exit, no traceback,
nothing written, nothing clobbered. Run as a table of commands (vpype style)."""

import pytest

from helpers import svg_text

DISC = '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="4"/>'
GOOD = svg_text(DISC)
INPUTS: dict[str, str | bytes] = {
    "malformed.svg": '<svg xmlns="http://www.w3.org/2000/svg">\n  <circle r="5">\n</svg>',
    "html.svg": "<html><body/></html>",
    "empty.svg": "",
    "blank.svg": "   \n",
    "binary.svg": b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00",
    "entity.svg": '<?xml version="1.0"?>\n<!DOCTYPE svg [<!ENTITY boom "lol">]>\n<svg xmlns="http://www.w3.org/2000/svg">&boom;</svg>',
    "external.svg": '<?xml version="1.0"?>\n<!DOCTYPE svg [<!ENTITY leak SYSTEM "file:///etc/passwd">]>\n<svg xmlns="http://www.w3.org/2000/svg"><text>&leak;</text></svg>',
    "bomb.svg": (
        '<?xml version="1.0"?>\n<!DOCTYPE svg [<!ENTITY a "aaaaaaaaaa">'
        '<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">]>\n'
        '<svg xmlns="http://www.w3.org/2000/svg"><text>&c;</text></svg>'
    ),
    "nan.svg": svg_text(DISC + '\n<path d="M NaN,10 L 20,20" stroke="#000"/>'),
    # A radius too large for a double, on line 2: svgelements's arcs of it gave a Python error's words.
    "huge.svg": svg_text(DISC + '\n<circle cx="50" cy="50" r="1e999" fill="#000"/>'),
    # A mask's shape no one can draw (an arc of overflowing radii), masking a disc on line 3.
    "bad-mask.svg": svg_text(
        '<mask id="m"><path d="M0,0 A1e308,1e308 0 0 1 10,10" fill="#fff"/></mask>\n\n'
        '<circle cx="100" cy="100" r="60" fill="#f5c27a" mask="url(#m)"/>'
    ),
    "open.svg": svg_text('<path d="M40,100 A60,60 0 1 1 100,160" fill="none" stroke="#000" stroke-width="2"/>'),
    "good.svg": GOOD,
}

NINE_SUNS = [a for k in range(9) for a in ("--sun", f"{40 * k},45")]

CASES = [
    # (arguments, exit code, words the one stderr line must hold)
    (
        ["shade", "malformed.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["malformed.svg:3:", "malformed XML"],
    ),
    (
        ["shade", "html.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["html.svg:1:", "not an SVG file"],
    ),
    (["shade", "empty.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"], 1, ["empty.svg", "empty file"]),
    (["shade", "blank.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"], 1, ["blank.svg", "empty file"]),
    (
        ["shade", "binary.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["binary.svg", "not an SVG file"],
    ),
    (
        ["shade", "entity.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["entity.svg", "entities are not allowed", "boom"],
    ),
    (
        ["shade", "external.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["external.svg", "entities are not allowed"],
    ),
    (
        ["shade", "bomb.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["bomb.svg", "entities are not allowed"],
    ),
    (
        ["shade", "nan.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["nan.svg:2:", "not a finite number"],
    ),
    (
        ["shade", "huge.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["huge.svg:2:", "<circle> has coordinates that are not finite numbers"],
    ),
    (
        ["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "3,3"],
        1,
        ["seed (3, 3)", "not inside a closed area"],
    ),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "160,100"], 1, ["seed (160, 100)", "on a line"]),
    (
        ["shade", "open.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["seed (100, 100)", "not inside a closed area"],
    ),
    (
        ["shade", "missing.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["missing.svg", "no such file"],
    ),
    (["shade", "good.svg", "-o", "good.svg", "--sun", "0,45", "--seed", "100,100"], 1, ["good.svg", "overwrite"]),
    (["shade", "good.svg", "-o", "./sub/../good.svg", "--sun", "0,45", "--seed", "100,100"], 1, ["overwrite"]),
    (
        ["shade", "good.svg", "-o", "nofolder/out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["nofolder", "folder does not exist"],
    ),
    (
        ["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--layer", "nope"],
        1,
        ["no layer labelled 'nope'"],
    ),
    (
        ["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--max-bytes", "10"],
        1,
        ["over the limit", "--max-bytes"],
    ),
    (  # the same limit, by its name among the others
        ["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--limit", "file_bytes=10"],
        1,
        ["over the limit of 10 bytes", "--max-bytes"],
    ),
    # usage errors: exit 2
    (["shade", "good.svg", "-o", "out.svg", "--sun", "45", "--seed", "100,100"], 2, ["--sun"]),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,nan", "--seed", "100,100"], 2, ["--sun"]),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,120", "--seed", "100,100"], 2, ["elevation"]),
    (["shade", "good.svg", "-o", "out.svg", "--light", "1,2", "--seed", "100,100"], 2, ["--light"]),
    (
        ["shade", "good.svg", "-o", "out.svg", *NINE_SUNS, "--seed", "100,100"],
        2,
        ["at most 8 key lights"],
    ),
    (["shade", "good.svg", "-o", "out.svg", "--seed", "100,100"], 2, ["give a light"]),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "a,b"], 2, ["a point"]),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45"], 1, ["no clicks", "svgshade"]),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--opacity", "2"], 2, ["opacity"]),
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--color", "red"], 2, ["#rrggbb"]),
    (["shade", "good.svg", "--sun", "0,45", "--seed", "100,100"], 2, ["--output"]),
    (["frobnicate"], 2, ["frobnicate"]),
    # Hostile values (issue 24): each one line, none an internal error.
    *[
        (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "1,1", "--limit", limit], 1, ["a limit is"])
        for limit in ("shapes=inf", "shapes=1e309", "shapes=nan", "shapes=1.5", "shapes=0", "shapes=" + "9" * 5000)
    ],
    (["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "area:" + "9" * 5000], 1, ["that many areas"]),
    (
        ["shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100", "--color", "#123456\n"],
        2,
        ["#rrggbb", "'#123456\\n'"],
    ),
    (["shade", "sub", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"], 1, ["sub", "is a folder, not a file"]),
    (["areas", "sub"], 1, ["sub", "is a folder, not a file"]),
    *[
        (["preview-light", "-o", "s.svg", "--sun", "135,40", "--radius", radius], 2, ["--radius"])
        for radius in ("1e300", "inf", "nan", "0")
    ],
    (["run", "sub"], 1, ["sub", "is a folder, not a file"]),
    (
        ["shade", "bad-mask.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "100,100"],
        1,
        ["bad-mask.svg:3:", "cannot read the clip or mask of <circle>"],
    ),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    for name, text in INPUTS.items():
        data = text if isinstance(text, bytes) else text.encode()
        (tmp_path / name).write_bytes(data)
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize(("args", "code", "words"), CASES, ids=[" ".join(c[0][:2] + c[0][-2:]) for c in CASES])
def test_bad_input_is_one_clear_line_and_writes_nothing(workdir, run, args, code, words):
    before = {p.name: p.read_bytes() for p in workdir.iterdir() if p.is_file()}
    status, out, err = run(*args)
    assert status == code, err
    assert "Traceback" not in err
    assert "Traceback" not in out
    for word in words:
        assert word.lower() in err.lower(), err
    if code == 1:
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert lines[0].startswith("svgshade: error: "), err
    after = {p.name: p.read_bytes() for p in workdir.iterdir() if p.is_file()}
    assert after == before, "something was written or changed"
    assert not any(p.name.endswith(".tmp") for p in workdir.rglob("*"))


def test_existing_output_survives_a_failed_run(workdir, run):
    (workdir / "out.svg").write_text("precious")
    status, _, _ = run("shade", "good.svg", "-o", "out.svg", "--sun", "0,45", "--seed", "3,3")
    assert status == 1
    assert (workdir / "out.svg").read_text() == "precious"


def test_entities_are_never_expanded_even_through_the_library(workdir):
    import svgshade

    with pytest.raises(svgshade.InputError, match="entities are not allowed"):
        svgshade.read_svg(workdir / "external.svg")
