"""mkdocs hooks for `make docs`: the README is the site's home page.

The README lives at the top of the repository, where GitHub shows it, and links into docs/;
the site takes it as ``index.md`` with those links made relative to docs/ itself. Nothing is
copied into docs/, so the README stays the one copy.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mkdocs.structure.files import File, Files

README = Path(__file__).resolve().parent.parent / "README.md"


def on_files(files: Files, config: Any) -> Files:
    """Add the README, its links into docs/ made site-relative, as the home page."""
    text = README.read_text().replace("](docs/", "](")
    files.append(File.generated(config, "index.md", content=text))
    return files
