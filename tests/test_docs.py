"""The documentation: a short README, every page in the site, and the site builds with every
link and every API reference resolved. (Each page's examples run in tests/test_cli.py and the
tests named there; its tables in tests/test_readme_table.py and tests/test_benchmarks.py.)"""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from helpers import ROOT, documentation


def test_every_page_is_in_the_site_and_every_site_page_exists():
    pages = {p.name for p in documentation()[1:]}
    assert pages == {p.name for p in (ROOT / "docs").glob("*.md")}
    assert all(p.exists() for p in documentation())


def test_the_readme_is_short_and_links_every_page():
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 150
    linked = set(re.findall(r"\]\(docs/([\w-]+\.md)\)", readme))
    assert linked >= {p.name for p in documentation()[1:]} - {"api.md"}


def test_no_page_links_a_section_of_another_by_the_readmes_old_anchors():
    for page in documentation():
        for target in re.findall(r"\]\((#[\w-]+)\)", page.read_text()):
            headings = re.findall(r"^#+ (.*)$", page.read_text(), flags=re.M)
            slugs = {"#" + re.sub(r"[^\w\- ]", "", h.lower()).replace(" ", "-") for h in headings}
            assert target in slugs, f"{page.name} links {target}, not one of its own headings"


@pytest.mark.process
def test_the_site_builds_strictly(tmp_path):
    """``make docs``'s last step: mkdocs in strict mode fails on a broken link, a missing page
    or an API reference that names nothing."""
    pytest.importorskip("mkdocs", reason="the docs extra (pip install -e '.[docs]')")
    environment = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT, capture_output=True, text=True, env=environment, check=False, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    home = (tmp_path / "site" / "index.html").read_text()
    assert "One example of each command" in home
    assert 'href="jobs/"' in home  # the README's links into docs/, made site-relative
    api = (tmp_path / "site" / "api" / "index.html").read_text()
    assert "build_shade" in api
    assert "read_svg" in api
