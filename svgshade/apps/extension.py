"""The Inkscape extension: where it goes, and installing it there.

The extension (``svgshade/data/inkscape``: two ``.inx`` menu entries and one script on
``inkex``) runs the ``svgshade`` command, so it is installed by copying three files into
the user's Inkscape extensions folder. Nothing of svgshade's own is imported there.
"""

from __future__ import annotations

import os
import sys
from importlib import resources
from pathlib import Path

from ..io.files import OutputBatch, make_folder

#: The extension's files, in svgshade's package data.
EXTENSION_FILES = ("svgshade_shade.inx", "svgshade_animation.inx", "svgshade_inkscape.py")


def user_extensions_folder(platform: str = sys.platform, environ: dict[str, str] | None = None) -> Path:
    """Where Inkscape 1.x looks for a user's extensions on this platform.

    Linux and the BSDs: ``$XDG_CONFIG_HOME/inkscape/extensions`` (``~/.config`` by default);
    macOS: ``~/Library/Application Support/org.inkscape.Inkscape/config/inkscape/extensions``;
    Windows: ``%APPDATA%\\inkscape\\extensions``.
    """
    env = dict(os.environ) if environ is None else environ
    home = Path(env.get("HOME") or Path.home())
    if platform == "darwin":
        return home / "Library" / "Application Support" / "org.inkscape.Inkscape" / "config" / "inkscape" / "extensions"
    if platform.startswith("win"):
        return Path(env.get("APPDATA") or home / "AppData" / "Roaming") / "inkscape" / "extensions"
    # The XDG spec: a relative XDG_CONFIG_HOME is invalid and is ignored.
    config = env.get("XDG_CONFIG_HOME") or ""
    return (Path(config) if Path(config).is_absolute() else home / ".config") / "inkscape" / "extensions"


def install_extension(folder: str | Path | None = None) -> list[Path]:
    """Copy the extension into ``folder`` (default: :func:`user_extensions_folder`), made if
    needed; an earlier copy is replaced. All three files or none: menu entries without
    their script would be half an extension. Returns the files written."""
    target = make_folder(user_extensions_folder() if folder is None else folder)
    files = [
        (name, (resources.files("svgshade") / "data" / "inkscape" / name).read_bytes()) for name in EXTENSION_FILES
    ]
    with OutputBatch() as batch:
        # The script executable: Inkscape runs it through its interpreter, but executable anyway.
        return [batch.add(target / name, data, executable=name.endswith(".py")) for name, data in files]
