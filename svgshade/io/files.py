"""Files in and out, safely: read only regular files, within a size limit; write atomically.

Reading: a path is opened without blocking and checked to be a regular file *before*
anything is read (a FIFO would block forever, a device could be read until memory runs
out), and the size limit is enforced while reading, not from ``stat()`` (a file can
grow, and ``/proc`` files report size 0).

Writing: every output goes to a temporary file beside it and is renamed into place, so
it is complete or absent whatever happens. An output may be a new file or an existing
regular file (or a symlink, which is replaced, never followed); a device, a FIFO, a
socket or a folder is refused. A new file gets the mode the umask gives; a replaced
file keeps its own. :class:`OutputBatch` writes several outputs all or nothing: every
temporary file is written first, and only then are they renamed.

Every operating-system error is one :class:`InputError` line naming the file: disk full,
a read-only folder, a name too long, a symlink loop.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import signal
import stat
import threading
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

from ..errors import InputError

#: Temporary files are named ``.svgshade-XXXXXXXX.tmp`` beside their output: short, so a
#: long output name fails as itself, not because the temporary name overflowed first.
TEMP_PREFIX, TEMP_SUFFIX = ".svgshade-", ".tmp"


def os_problem(exc: OSError) -> str:
    """An operating-system error in words: its ``strerror`` (``No space left on device``)."""
    return exc.strerror or type(exc).__name__


def read_regular(path: str | Path, max_bytes: int, what: str = "file") -> bytes:
    """The bytes of the regular file at ``path``, at most ``max_bytes`` of them.

    Refuses missing, unreadable and special files (a folder, a FIFO, a device, a
    socket) and files longer than the limit, each with one line naming the file.
    """
    path = Path(path)
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise InputError(f"no such {what}", path) from None
    except PermissionError:
        raise InputError("permission denied", path) from None
    except OSError as exc:
        raise InputError(f"cannot read the {what}: {os_problem(exc)}", path) from None
    mode = os.fstat(fd).st_mode  # before fdopen, which refuses a folder with its own error
    if not stat.S_ISREG(mode):
        os.close(fd)
        if stat.S_ISDIR(mode):
            raise InputError("is a folder, not a file", path)
        raise InputError(f"is not a regular file ({_kind(mode)}); only files are read", path)
    with os.fdopen(fd, "rb") as handle:
        try:
            data = handle.read(max_bytes + 1)
        except OSError as exc:
            raise InputError(f"cannot read the {what}: {os_problem(exc)}", path) from None
    if len(data) > max_bytes:
        raise InputError(f"{what} is over the limit of {max_bytes} bytes (raise it with --max-bytes)", path)
    return data


def _kind(mode: int) -> str:
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a plain file"


def resolved(path: str | Path) -> Path:
    """``path`` made absolute with its symlinks followed; a symlink loop is one line."""
    try:
        return Path(path).resolve()
    except (OSError, RuntimeError) as exc:  # Python 3.11 raises RuntimeError on a loop
        problem = os_problem(exc) if isinstance(exc, OSError) else "Too many levels of symbolic links"
        raise InputError(f"cannot follow the path: {problem}", path) from None


def same_file(a: str | Path, b: str | Path) -> bool:
    """Whether two paths name one file (the same path once resolved, or the same inode)."""
    return a in Inputs.of([b])


def make_folder(path: str | Path) -> Path:
    """Make the output folder ``path`` (and its parents) if it is not there; one line when it
    cannot be (a file in the way, a read-only parent)."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise InputError("the output folder is a file, not a folder", path) from None
    except OSError as exc:
        raise InputError(f"cannot make the output folder: {os_problem(exc)}", path) from None
    return path


@dataclass(frozen=True)
class Inputs:
    """The files no output may be, each known by its resolved path and, where it exists, its
    inode: what :func:`same_file` compares, worked out once. A run of n frames checks n
    outputs against n inputs; comparing pairs would resolve n squared paths."""

    paths: frozenset[Path]
    inodes: frozenset[tuple[int, int]]

    @classmethod
    def of(cls, files: Iterable[str | Path]) -> Inputs:
        files = list(files)
        inodes = set()
        for file in files:
            with contextlib.suppress(OSError):  # one not there (yet) is known by its path alone
                found = os.stat(file)
                inodes.add((found.st_dev, found.st_ino))
        return cls(frozenset(resolved(f) for f in files), frozenset(inodes))

    def __contains__(self, path: object) -> bool:
        if not isinstance(path, (str, Path)):
            return False
        if resolved(path) in self.paths:
            return True
        try:
            found = os.stat(path)
        except OSError:  # not there (yet)
            return False
        return (found.st_dev, found.st_ino) in self.inodes


def check_output(path: str | Path, inputs: Inputs | Iterable[str | Path] = ()) -> Path:
    """Refuse an output that would overwrite an input, lies in no folder, or is not a
    regular file (a folder, a device, a FIFO, a socket); return it as a :class:`Path`."""
    path = Path(path)
    if path in (inputs if isinstance(inputs, Inputs) else Inputs.of(inputs)):
        raise InputError("the output would overwrite an input; choose another output file", path)
    parent = path.parent if str(path.parent) else Path(".")
    try:
        if not parent.is_dir():
            raise InputError("the output folder does not exist", parent)
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return path  # a new file
    except OSError as exc:
        raise InputError(f"cannot write: {os_problem(exc)}", path) from None
    if stat.S_ISDIR(mode):
        raise InputError("the output is a folder, not a file", path)
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode)):
        raise InputError(f"the output is {_kind(mode)}, not a file; only files are written", path)
    return path


def _mode_for(path: Path, executable: bool = False) -> int:
    """The mode an output gets: a replaced regular file's own, else what the umask allows
    (with the execute bits, for an ``executable`` one)."""
    mask = os.umask(0)
    os.umask(mask)
    wanted = (0o777 if executable else 0o666) & ~mask
    try:
        st = os.lstat(path)
        if stat.S_ISREG(st.st_mode):
            return stat.S_IMODE(st.st_mode) | (wanted & 0o111)
    except OSError:
        pass
    return wanted


#: A temporary file of svgshade's: its writer's process id, and a random part.
_OUR_TEMPORARY = re.compile(rf"{re.escape(TEMP_PREFIX)}(\d{{1,10}})-[0-9a-f]{{12}}{re.escape(TEMP_SUFFIX)}")
_SWEPT: set[str] = set()  # the folders this process has swept


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Remove the temporary files a killed run of svgshade left in ``folder`` (SIGKILL gives
    it no chance to): those whose writer process no longer exists. Once a folder a process;
    anyone else's files, and a running writer's, are never touched. Returns those removed."""
    key = str(folder.resolve()) if folder.exists() else str(folder)
    if key in _SWEPT:
        return []
    _SWEPT.add(key)
    removed = []
    with contextlib.suppress(OSError):
        for entry in os.scandir(folder):
            found = _OUR_TEMPORARY.fullmatch(entry.name)
            if found is None or int(found.group(1)) == os.getpid() or _alive(int(found.group(1))):
                continue
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True  # someone else's process (or no pid at all): leave its files
    return True


class OutputBatch:
    """Several outputs written all or nothing.

    ``add()`` checks an output and writes its temporary file at once; leaving the
    ``with`` block renames every temporary file into place, or, on any error
    (an interruption included), removes them all and leaves every output as it was.
    """

    def __init__(self) -> None:
        self._pending: list[tuple[str, Path]] = []
        self._new: set[str] = set()  # temporary files whose output must not exist yet

    def __enter__(self) -> OutputBatch:
        return self

    def add(
        self,
        path: str | Path,
        data: bytes,
        inputs: Inputs | Iterable[str | Path] = (),
        *,
        executable: bool = False,
        new: bool = False,
    ) -> Path:
        """Check ``path`` as an output (never one of ``inputs``) and write ``data`` to its
        temporary file; ``executable`` sets the execute bits the umask allows. A ``new``
        output is created, never written over: linked into place (atomic, and refused if
        the name exists by then) rather than renamed."""
        path = check_output(path, inputs)
        parent = path.parent if str(path.parent) else Path(".")
        remove_stale_temporaries(parent)
        fd, tmp = self._temporary(parent, path)
        try:
            # Atomic against interruption (Ctrl-C, a crash): the rename is all or nothing.
            # No fsync: durability across power loss would cost a disk flush a file, which
            # outweighs writing a frame; a rename is atomic without it.
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
            os.chmod(tmp, _mode_for(path, executable))
        except OSError as exc:
            raise InputError(f"cannot write: {os_problem(exc)}", path) from None
        if new:
            self._new.add(tmp)
        return path

    def _temporary(self, parent: Path, path: Path) -> tuple[int, str]:
        """A new temporary file beside ``path``, recorded for removal *before* it is made,
        so no interruption can leave one behind unrecorded."""
        for _ in range(100):
            tmp = str(parent / f"{TEMP_PREFIX}{os.getpid()}-{secrets.token_hex(6)}{TEMP_SUFFIX}")
            self._pending.append((tmp, path))
            try:
                return os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o600), tmp
            except FileExistsError:
                self._pending.pop()  # someone else's: not ours to remove
            except OSError as exc:
                self._pending.pop()
                raise InputError(f"cannot write: {os_problem(exc)}", path) from None
        raise InputError("cannot write: no free temporary name beside it", path)

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, traceback: TracebackType | None
    ) -> None:
        # Held: a Ctrl-C or SIGTERM now waits until every output is renamed (or every
        # temporary file removed), then stops the run as usual.
        with _signals_held():
            self._finish(kind is None)

    def _finish(self, rename: bool) -> None:
        try:
            if rename:
                for tmp, path in self._pending:
                    try:
                        if tmp in self._new:
                            os.link(tmp, path)  # the temporary file itself is removed below
                        else:
                            os.replace(tmp, path)
                    except FileExistsError:
                        raise InputError(_WRITTEN_MEANWHILE, path) from None
                    except OSError as exc:
                        raise InputError(f"cannot write: {os_problem(exc)}", path) from None
        finally:
            for tmp, _ in self._pending:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(tmp)
            self._pending.clear()
            self._new.clear()


#: The signals that stop a run: Ctrl-C, a kill, and a closed terminal's hang-up. The command
#: line turns each into a clean stop; they are held back while outputs are renamed into place.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold the signals that stop a run (:data:`STOP_SIGNALS`) back (in the main thread,
    where Python runs their handlers) until the block ends; they are delivered then."""
    held = set(STOP_SIGNALS)
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def atomic_write(path: str | Path, data: bytes, inputs: Iterable[str | Path] = ()) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename (see the module
    docstring). Refuses to write over any of ``inputs``; on failure nothing is left behind
    and an existing ``path`` is unchanged."""
    with OutputBatch() as batch:
        return batch.add(path, data, inputs)


def write_over_own(path: str | Path, data: bytes, previous: bytes | None, inputs: Iterable[str | Path] = ()) -> Path:
    """:func:`atomic_write`, but only over what the caller itself last read or wrote there:
    ``previous`` is that file's bytes, or ``None`` when it had none, and the file is then
    created exclusively (it must not have appeared meanwhile). Anything else there, another
    session's job written since, is refused, not replaced.

    The exclusive create is :class:`OutputBatch`'s ``new`` output. A later write compares
    the file with ``previous`` just before its rename; another writer in that instant is
    not caught (no lock file is kept).
    """
    path = check_output(path, inputs)
    if previous is not None:
        try:
            current: bytes | None = path.read_bytes()
        except FileNotFoundError:
            current = None  # taken away since: nothing of anyone's is lost by writing it
        except OSError as exc:
            raise InputError(f"cannot read: {os_problem(exc)}", path) from None
        if current is not None and current != previous:
            raise InputError(_CHANGED, path)
        return atomic_write(path, data, inputs)
    if os.path.lexists(path):
        raise InputError(_CHANGED, path)
    with OutputBatch() as batch:  # and if it appears in the meantime, the link says so
        return batch.add(path, data, inputs, new=True)


_CHANGED = "someone else wrote this file after this session opened it; it is kept: save elsewhere, or reopen it"
_WRITTEN_MEANWHILE = "someone else wrote this file while this was written; it is kept"
