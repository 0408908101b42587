"""A Dask cluster as a ``concurrent.futures`` executor, for sweeps too large for one machine.

Dask is optional (``pip install 'svgshade[dask]'``) and imported only here, when a sweep
asks for it. The cluster's workers need svgshade installed; they need no shared folder,
since every task carries its frames' bytes and sends its outputs back as bytes
(:mod:`svgshade.variations`).
"""

from __future__ import annotations

from concurrent.futures import Executor
from typing import Any

from .errors import InputError

#: How long to wait for a scheduler to answer, in seconds.
CONNECT_SECONDS = 10.0


class DaskExecutor:
    """The executor of a connected ``distributed.Client``, and the client to close."""

    def __init__(self, address: str, seconds: float | None = None) -> None:
        seconds = CONNECT_SECONDS if seconds is None else seconds
        try:
            import distributed
        except ImportError:
            raise InputError("Dask is not installed: pip install 'svgshade[dask]'", "--dask") from None
        try:
            self.client: Any = distributed.Client(address, timeout=f"{seconds}s", set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            problem = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise InputError(
                f"cannot reach the Dask scheduler at {address} within {seconds:g} s ({problem})", "--dask"
            ) from None
        # pure=False: tasks are never reused, so Dask need not hash their bytes into keys.
        self.executor: Executor = self.client.get_executor(pure=False)

    def close(self) -> None:
        self.client.close()
