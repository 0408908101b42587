"""Regenerate fixtures/expected/ after a deliberate change to the engine's output: ``python docs/make_reference.py``."""

from pathlib import Path

from lxml import etree

from svgshade.safexml import parse_svg_bytes
from svgshade_cli.main import main

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "fixtures" / "expected" / "1F600-shaded.c14n.svg"

if __name__ == "__main__":
    tmp = OUT.with_suffix(".tmp.svg")
    main(["shade", str(ROOT / "fixtures/openmoji/1F600.svg"), "-o", str(tmp), "--sun", "135,40", "--seed", "36,20"])
    OUT.write_bytes(etree.tostring(parse_svg_bytes(tmp.read_bytes(), tmp), method="c14n"))
    tmp.unlink()
    print(OUT)
