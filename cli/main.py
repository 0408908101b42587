"""The ``svgshade`` command: typer app, error reporting, exit codes.

Exit codes: 0 done, 1 bad input (one line on stderr per mistake, nothing written),
2 bad usage (typer's own message), 3 a shade lost with ``run --strict``, 70 a bug in svgshade.
"""

from __future__ import annotations

import os
import signal
import sys
from typing import Annotated

import typer

from svgshade import __version__
from svgshade.errors import InputError

from .areas import areas
from .demo import demo
from .preview import preview_light
from .render import render
from .run import run
from .shade import shade

app = typer.Typer(
    name="svgshade",
    help="2D cel shading for SVG line drawings: shades from one click, no 3D model.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    pretty_exceptions_show_locals=False,
)
app.command()(shade)
app.command()(run)
app.command("preview-light")(preview_light)
app.command()(render)
app.command()(areas)
app.command()(demo)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"svgshade {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool | None, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = None,
) -> None:
    """svgshade: shades and self-shadows for SVG line drawings (Hudon et al., 2018)."""


class Terminated(BaseException):
    """SIGTERM, raised where the program is so that temporary files are cleaned up."""


def _terminate(signum: int, frame: object) -> None:
    raise Terminated()


def main(argv: list[str] | None = None) -> int:
    """Run the app; input errors become one line on stderr and exit status 1."""
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return _main(argv)
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(argv: list[str] | None) -> int:
    try:
        result = app(args=argv, prog_name="svgshade", standalone_mode=False)
    except InputError as exc:
        for line in str(exc).splitlines():  # a job file's mistakes come one to a line
            print(f"svgshade: error: {line}", file=sys.stderr)
        return 1
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        print("svgshade: aborted", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("svgshade: interrupted; outputs already written are complete, the rest were not started", file=sys.stderr)
        return 130
    except Terminated:
        print("svgshade: terminated; outputs already written are complete, the rest were not started", file=sys.stderr)
        return 143
    except Exception as exc:  # click's usage errors arrive here too
        usage = _usage_error(exc)
        if usage is not None:
            return usage
        if os.environ.get("SVGSHADE_DEBUG"):
            raise
        print(
            f"svgshade: internal error: {type(exc).__name__}: {exc} (set SVGSHADE_DEBUG=1 for details)", file=sys.stderr
        )
        return 70
    return result if isinstance(result, int) else 0


def _usage_error(exc: Exception) -> int | None:
    """Print a click usage error the way click would, and return its exit code."""
    show = getattr(exc, "show", None)
    code = getattr(exc, "exit_code", None)
    if callable(show) and isinstance(code, int):
        show(file=sys.stderr)
        return code
    return None


if __name__ == "__main__":
    sys.exit(main())
