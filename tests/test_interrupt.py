"""Never losing work: an interrupted run leaves every output complete or absent; a rerun completes."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from lxml import etree

pytestmark = pytest.mark.process  # signals sent to a real svgshade process

FRAMES = 30


def ball_frame(f: int) -> str:
    balls = "".join(
        f'<ellipse cx="{80 + 160 * b + 2 * f}" cy="{150 + f}" rx="50" ry="{50 - 0.1 * f}" '
        f'fill="#e85d4a" stroke="#222" stroke-width="3"/>'
        for b in range(4)
    )
    return f'<svg xmlns="http://www.w3.org/2000/svg" width="900" height="300" viewBox="0 0 900 300">{balls}</svg>'


@pytest.fixture
def job(tmp_path):
    (tmp_path / "frames").mkdir()
    for f in range(1, FRAMES + 1):
        (tmp_path / "frames" / f"f_{f:02d}.svg").write_text(ball_frame(f))
    shades = "".join(f"  - {{name: b{b}, seeds: [{{frame: 1, at: [{82 + 160 * b}, 151]}}]}}\n" for b in range(4))
    path = tmp_path / "job.yaml"
    path.write_text(
        f"frames: frames/f_*.svg\noutput: out\nlight: {{sun: {{azimuth: 135, elevation: 45}}}}\nshades:\n{shades}"
    )
    return path


def check_outputs(out: Path) -> int:
    """Every output present is a complete shaded frame; no temporary file is left. Returns the count."""
    if not out.exists():
        return 0
    assert not [p.name for p in out.iterdir() if p.name.endswith(".tmp")]
    frames = sorted(out.glob("f_*.svg"))
    for path in frames:
        root = etree.fromstring(path.read_bytes())  # parses: it is complete
        assert root.xpath("//*[@id='svgshade-shading']"), path
    return len(frames)


@pytest.mark.parametrize(
    ("sig", "code"),
    [(signal.SIGTERM, 143), (signal.SIGINT, 130), (signal.SIGHUP, 129)],
    ids=["sigterm", "ctrl-c", "hang-up"],
)
def test_an_interrupted_run_leaves_outputs_complete_or_absent(job, sig, code):
    exe = Path(sys.executable).with_name("svgshade")
    # Quick runs to time a whole run, then interrupts spread over it.
    start = time.monotonic()
    subprocess.run([exe, "run", job, "--quiet"], check=True, capture_output=True)
    whole = time.monotonic() - start
    out = job.parent / "out"
    interrupted = 0
    for share in (0.15, 0.35, 0.55, 0.7, 0.8, 0.9, 0.95):
        for p in out.glob("*"):
            p.unlink()
        proc = subprocess.Popen([exe, "run", job, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        time.sleep(whole * share)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
        # 0: it finished first; otherwise stopped, with one line saying so, whether it was
        # still starting up, running or ending. -signal: the signal came before the
        # interpreter ran any of svgshade at all.
        assert proc.returncode in (0, code, -sig), (proc.returncode, err)
        assert b"Traceback" not in err
        if proc.returncode == code:
            interrupted += 1
            said = [line for line in err.splitlines() if line.strip()]
            assert len(said) == 1, err
            assert said[0].startswith((b"svgshade: interrupted", b"svgshade: terminated", b"svgshade: hung up")), err
        check_outputs(out)
    assert interrupted > 0
    subprocess.run([exe, "run", job, "--quiet"], check=True, capture_output=True)
    assert check_outputs(out) == FRAMES
    assert (out / "report.json").exists()


def test_a_failed_rerun_keeps_the_earlier_outputs(job):
    exe = Path(sys.executable).with_name("svgshade")
    subprocess.run([exe, "run", job, "--quiet"], check=True, capture_output=True)
    out = job.parent / "out"
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    (job.parent / "frames" / "f_07.svg").write_text("<svg")  # one frame now unreadable
    result = subprocess.run([exe, "run", job, "--quiet"], capture_output=True, check=False)
    assert result.returncode == 1
    assert b"f_07.svg" in result.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_a_pool_stopped_while_its_workers_send_results_lets_the_process_end(tmp_path):
    """svgshade.apps.pools.stop_pool, interrupted while both workers are sending results far larger
    than a pipe holds: the workers are terminated mid-message, and the process still ends
    (CPython's pool thread would wait forever for the rest of the message, and Python joins it
    at exit: without the fix, every run of this script hangs), quietly."""
    script = tmp_path / "stop.py"
    script.write_text(
        "import time\n"
        "from svgshade.apps.pools import started_pool, stop_pool\n"
        "def big(n):\n"
        "    return b'x' * n\n"
        "if __name__ == '__main__':\n"
        "    pool = started_pool(2)\n"
        "    futures = [pool.submit(big, 50_000_000) for _ in range(40)]\n"
        "    futures[0].result()  # results are flowing: the next ones are being sent\n"
        "    time.sleep(0.05)\n"
        "    stop_pool(pool, interrupted=True)\n"
        "    print('stopped', flush=True)\n"
    )
    done = subprocess.run([sys.executable, script], capture_output=True, text=True, timeout=30, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "stopped\n"
    assert "Traceback" not in done.stderr  # nor the pool's thread, marking its cancelled tasks broken


def signalled(script: Path, ready: str, sig: int) -> tuple[int, str, str]:
    """Run ``script``, send it ``sig`` once it has said ``ready`` on stderr, and return its
    exit status and what it printed after that."""
    proc = subprocess.Popen([sys.executable, script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    assert proc.stderr.readline() == ready
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=20)
    return proc.returncode, out, err


def test_a_signal_while_the_command_ends_exits_quietly_with_its_output(tmp_path):
    """A SIGTERM after the command's work, while Python tears down (here, slowly): the process
    exits 143 at once with what it printed flushed, not killed by the signal with it lost."""
    script = tmp_path / "ending.py"
    script.write_text(
        "import atexit, sys, time\n"
        "import svgshade_cli.main\n"
        "def work(argv):\n"
        "    print('all written')  # stdout is a pipe: buffered\n"
        "    atexit.register(time.sleep, 30)  # a slow teardown\n"
        "    atexit.register(lambda: print('tearing down', file=sys.stderr, flush=True))\n"
        "    return 0\n"
        "svgshade_cli.main.main = work\n"
        "from svgshade_cli.entry import main\n"
        "sys.exit(main())\n"
    )
    code, out, err = signalled(script, "tearing down\n", signal.SIGTERM)
    assert code == 128 + signal.SIGTERM
    assert out == "all written\n"
    assert err == "svgshade: terminated as it finished; everything was written\n"


def test_a_signal_while_the_command_starts_says_so_in_one_line(tmp_path):
    """A Ctrl-C while the heavy imports run (here held up): one line, exit 130, nothing read."""
    script = tmp_path / "starting.py"
    script.write_text(
        "import sys, time\n"
        "import svgshade_cli.entry as entry\n"
        "import builtins\n"
        "real = builtins.__import__\n"
        "def slow(name, *args, **kwargs):\n"
        "    if name == 'main' or name.endswith('.main'):\n"
        "        print('importing', file=sys.stderr, flush=True)\n"
        "        time.sleep(30)\n"
        "    return real(name, *args, **kwargs)\n"
        "builtins.__import__ = slow\n"
        "sys.exit(entry.main())\n"
    )
    code, _, err = signalled(script, "importing\n", signal.SIGINT)
    assert code == 128 + signal.SIGINT
    assert err == "svgshade: interrupted before it started; nothing was read or written\n"


def test_a_killed_runs_temporaries_are_removed_by_the_next_run(tmp_path, run, write_svg_file):
    """SIGKILL leaves a run's temporary files behind: the next write into that folder
    removes those whose writer is gone, and keeps a running writer's and anyone else's."""
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    out = tmp_path / "out"
    out.mkdir()
    stale = out / f".svgshade-{dead.pid}-0123456789ab.tmp"
    running = out / f".svgshade-{os.getppid()}-0123456789ab.tmp"  # this test's parent: alive
    other = out / ".other-tool.tmp"
    for path in (stale, running, other):
        path.write_text("half a file")
    path = write_svg_file('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>')
    code, _, err = run("shade", path, "-o", out / "shaded.svg", "--sun", "135,40", "--seed", "100,100")
    assert code == 0, err
    assert not stale.exists()
    assert running.exists()
    assert other.exists()
    assert (out / "shaded.svg").is_file()
