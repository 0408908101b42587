"""Compressed SVG (.svgz) is read everywhere an .svg is, within the same limits (issue 9)."""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest

import svgshade
from helpers import svg_text
from svgshade.errors import InputError
from svgshade.io.safexml import read_limited

DISC = '<circle cx="100" cy="100" r="60" fill="#fd8" stroke="#000" stroke-width="2"/>'


@pytest.fixture
def svgz(tmp_path):
    path = tmp_path / "disc.svgz"
    path.write_bytes(gzip.compress(svg_text(DISC).encode()))
    return path


def test_a_compressed_drawing_is_shaded_and_written_compressed(svgz, run, tmp_path):
    out = tmp_path / "out.svgz"
    code, _, err = run("shade", svgz, "-o", out, "--sun", "135,40", "--seed", "100,100")
    assert code == 0, err
    text = gzip.decompress(out.read_bytes()).decode()
    assert 'class="svgshade-shade"' in text
    drawing = svgshade.read_svg(out)  # and svgshade reads its own output back
    assert drawing.document.getroot().find('.//{*}g[@id="svgshade-shading"]') is not None


def test_a_compressed_drawing_reads_like_the_plain_one(svgz, tmp_path):
    plain = tmp_path / "disc.svg"
    plain.write_text(svg_text(DISC))
    a = svgshade.build_shade(svgshade.read_svg(svgz), svgshade.Sun(135, 40), (100, 100))
    b = svgshade.build_shade(svgshade.read_svg(plain), svgshade.Sun(135, 40), (100, 100))
    assert a.geometry.symmetric_difference(b.geometry).area < 1e-9


def test_a_gzip_bomb_is_refused_by_its_unpacked_size(tmp_path):
    bomb = tmp_path / "bomb.svgz"
    bomb.write_bytes(gzip.compress(b"<svg>" + b" " * 50_000_000 + b"</svg>"))
    assert bomb.stat().st_size < 100_000
    with pytest.raises(InputError, match="unpacks to over the limit of 1000000 bytes"):
        read_limited(bomb, max_bytes=1_000_000)


def test_broken_compressed_data_is_one_clear_line(tmp_path):
    broken = tmp_path / "broken.svgz"
    broken.write_bytes(gzip.compress(svg_text(DISC).encode())[:40])
    with pytest.raises(InputError, match=r"broken\.svgz: .*(gzip|compressed)"):
        svgshade.read_svg(broken)


def test_padding_and_many_members_unpack_in_one_pass(monkeypatch):
    """NUL padding (a megabyte of it, between members and after the last) is skipped, and
    20,000 members unpack, with every input byte handed to zlib about once: linear work,
    where a byte-at-a-time strip and a copy of the rest per member were quadratic (1 MB of
    padding took 38 s)."""
    import gzip
    import zlib

    from svgshade.io import safexml

    fed = []
    real = zlib.decompressobj

    class Counting:
        def __init__(self, wbits: int) -> None:
            self.inner = real(wbits)

        def decompress(self, data, max_length=0):
            fed.append(len(data))
            return self.inner.decompress(data, max_length)

        def __getattr__(self, name):
            return getattr(self.inner, name)

    monkeypatch.setattr(zlib, "decompressobj", Counting)
    svg = b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"/>'
    half = len(svg) // 2
    padded = gzip.compress(svg[:half]) + b"\0" * 1000 + gzip.compress(svg[half:]) + b"\0" * 1_000_000
    assert safexml._gunzip(padded, 10**7, Path("p.svgz")) == svg
    assert sum(fed) < 2 * len(padded) - 1_000_000  # the padding itself is never fed
    fed.clear()
    members = b"".join(gzip.compress(b"<g/>") for _ in range(20_000))
    assert safexml._gunzip(members, 10**7, Path("m.svgz")) == b"<g/>" * 20_000
    assert sum(fed) <= 3 * len(members) + 20_000 * safexml._FIRST_FEED  # each member fed about its own size
