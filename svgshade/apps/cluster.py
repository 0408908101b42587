"""A Dask cluster as a ``concurrent.futures`` executor, for sweeps too large for one machine.

Dask is optional (``pip install '.[dask]'`` in the checkout) and imported only here, when a sweep
asks for it. The cluster's workers need svgshade installed; they need no shared folder,
since every task carries its frames' bytes and sends its outputs back as bytes
(:mod:`svgshade.apps.variations`).
"""

from __future__ import annotations

from concurrent.futures import Executor
from typing import Any

from ..errors import InputError

#: How long to wait for a scheduler to answer, in seconds.
CONNECT_SECONDS = 10.0

#: Dask settings for a sweep's scheduler and workers, as the README's commands set them
#: (``DASK_DISTRIBUTED__...`` variables) and the benchmark's and tests' local clusters do.
#: A sweep's tasks are short and CPU-bound, and a small cluster's machines run nothing else;
#: Dask's own clocks, meant for long tasks on big machines, then cost a sweep its cores:
#:
#: * the profiler samples every worker thread many times a second, which costs a sweep of
#:   short tasks several percent of its CPU;
#: * every server checks its event loop (``admin.tick.interval``, only to warn of a blocked
#:   loop), and every worker and nanny reads its memory (``worker.memory.monitor-interval``,
#:   for spilling and pausing), many times a second too: an idle local cluster then keeps a
#:   tenth of a core busy, which a sweep on a small machine pays in time. ``benchmarks/
#:   bench_sweep.py`` measures the difference.
#:
#: A worker still checks its memory every second: a sweep's task holds a few frames and
#: their outputs, megabytes, not gigabytes.
SWEEP_CONFIG: dict[str, object] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
}


class DaskExecutor:
    """The executor of a connected ``distributed.Client``, and the client to close."""

    def __init__(self, address: str, seconds: float | None = None) -> None:
        seconds = CONNECT_SECONDS if seconds is None else seconds
        try:
            import distributed
        except ImportError:
            raise InputError("Dask is not installed: pip install '.[dask]' in svgshade's checkout", "--dask") from None
        _handshake(address, seconds)
        try:
            self.client: Any = distributed.Client(address, timeout=f"{seconds}s", set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise _unreachable(address, seconds, exc) from None
        # pure=False: tasks are never reused, so Dask need not hash their bytes into keys.
        self.executor: Executor = self.client.get_executor(pure=False)

    def close(self) -> None:
        self.client.close()


def _handshake(address: str, seconds: float) -> None:
    """Connect to the scheduler and exchange Dask's handshake, all within ``seconds``, or
    raise the one-line error: Dask's own connect waits for ever on a port that accepts and
    never answers, a port that answers garbage gets it to allocate exabytes, and a failed
    ``Client`` leaves a traceback from its ``__del__``. Nothing is left open."""
    import asyncio

    from distributed.comm.core import connect
    from distributed.security import Security

    async def probe() -> None:
        arguments = Security().get_connection_args("client")  # tls:// as the client will connect
        comm = await asyncio.wait_for(connect(address, timeout=seconds, **arguments), seconds)
        await comm.close()

    try:
        asyncio.run(probe())
    except Exception as exc:  # a stranger's port: whatever it answers is one line
        raise _unreachable(address, seconds, exc) from None


def _unreachable(address: str, seconds: float, exc: BaseException) -> InputError:
    if isinstance(exc, TimeoutError):
        problem = "no answer"
    elif isinstance(exc, OSError | ValueError | TimeoutError):
        problem = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    else:
        problem = f"what it answered is not Dask's ({type(exc).__name__})"
    return InputError(f"cannot reach the Dask scheduler at {address} within {seconds:g} s ({problem})", "--dask")
