"""``svgshade studio``: click, drag the light, watch every shade follow, in a browser."""

from __future__ import annotations

import html
import os
import shutil
import socket
import tempfile
import threading
import webbrowser
from pathlib import Path
from typing import Annotated

import typer

from svgshade.io.limits import DEFAULT_MAX_BYTES

from .options import LimitSettings, MaxBytes, limits
from .output import say


def studio(
    source: Annotated[Path, typer.Argument(metavar="FILE.svg|JOB.yaml", help="A drawing, or a job to go on with.")],
    port: Annotated[int, typer.Option("--port", help="The port on 127.0.0.1 (0: any free one).", min=0, max=65535)] = 0,
    no_browser: Annotated[bool, typer.Option("--no-browser", help="Print the address; open no browser.")] = False,
    job: Annotated[
        Path | None,
        typer.Option("--job", metavar="JOB.yaml", help="Where Save writes a drawing's job (default: NAME.job.yaml)."),
    ] = None,
    max_bytes: MaxBytes = DEFAULT_MAX_BYTES,
    limit: LimitSettings = None,
) -> None:
    """Shade a drawing or a job interactively: a page on 127.0.0.1, at an address with a
    token that every request must present. Ctrl-C stops it."""
    import uvicorn

    from svgshade.apps.studio import Session
    from svgshade.apps.studio_server import MAX_REQUEST_BYTES, make_app, new_token
    from svgshade.apps.variations import default_workers

    session = Session.open(source, job, limits=limits(limit, max_bytes))
    listener = _listen(port)
    redirect: Path | None = None
    try:
        session.use_every_core(default_workers())  # forks: before any thread starts
        bound = listener.getsockname()[1]
        token = new_token()
        url = f"http://127.0.0.1:{bound}/?token={token}"
        config = uvicorn.Config(
            make_app(session, token, bound), log_level="warning", ws_max_size=MAX_REQUEST_BYTES, lifespan="off",
            ws="websockets-sansio",
        )  # fmt: skip
        server = uvicorn.Server(config)
        say(f"svgshade studio on {source}: {url}")
        say("Ctrl-C stops it.")
        if not no_browser:
            redirect = redirect_file(url)
            threading.Timer(0.5, webbrowser.open, args=(redirect.as_uri(),)).start()
        server.run(sockets=[listener])
    except KeyboardInterrupt:
        pass  # uvicorn hands the Ctrl-C it caught back once it has stopped
    finally:
        listener.close()
        session.close()
        if redirect is not None:
            shutil.rmtree(redirect.parent, ignore_errors=True)
    say("svgshade studio stopped")


def redirect_file(url: str) -> Path:
    """A page only this user can read that sends the browser on to ``url``: the browser is
    handed its path, so the token is never on a command line any local user can read with
    ``ps`` (Jupyter does the same). In a folder of its own, removed when the studio stops."""
    folder = Path(tempfile.mkdtemp(prefix="svgshade-studio-"))  # mode 0700
    path = folder / "open.html"
    target = html.escape(url, quote=True)
    page = (
        f'<!DOCTYPE html><meta charset="utf-8"><meta http-equiv="refresh" content="0;url={target}">'
        f'<title>svgshade studio</title><p><a href="{target}">Open the studio</a></p>\n'
    )
    descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(descriptor, "w", encoding="utf-8") as handle:
        handle.write(page)
    return path


def _listen(port: int) -> socket.socket:
    """A socket listening on 127.0.0.1:``port`` (0: any free port), and only there."""
    from svgshade.errors import InputError

    listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        listener.bind(("127.0.0.1", port))
        listener.listen(128)  # connections wait in the queue until the server takes them
    except OSError as exc:
        listener.close()
        raise InputError(f"cannot listen on 127.0.0.1:{port}: {exc.strerror}", "--port") from None
    return listener
