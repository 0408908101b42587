"""The benchmarks run (at their smallest size), and the Speed page's numbers are their output.

vpype's way: a benchmark that only prints rots; one that runs as a test keeps working, and a
README table that must equal what ``make bench`` wrote cannot drift from the measurement.
"""

from __future__ import annotations

import json
import math
import time

import pytest

from benchmarks import (
    bench_cast,
    bench_job,
    bench_shade,
    bench_startup,
    bench_studio,
    bench_surface,
    bench_sweep,
    bench_track,
    bench_visible,
    bench_whole,
)
from benchmarks.common import RESULTS, SPEED_PAGE, marked_section
from benchmarks.run import BENCHMARKS, measured_apart, tables
from svgshade.apps.variations import frame_chunks


def test_the_shade_benchmark_builds_a_full_line_at_its_smallest_size():
    result = bench_shade.measure("smoke")
    (row,) = result["rows"]
    assert row["points"] > 40  # the paper's reference line has 56 points; ours has about 63
    assert row["rebuild_s"] > 0
    assert row["first_s"] > 0
    assert "| 1," in bench_shade.table(result)


def test_the_job_benchmark_carries_every_shade_at_its_smallest_size():
    result = bench_job.measure("smoke")
    carried = (result["frames"] - 1) * result["shades"]
    assert (result["propagated"], result["lost"]) == (carried, 0)
    assert result["run_s"] > 0
    assert result["floor_s"] > 0


def test_the_visible_benchmark_finds_the_body_and_its_spots_and_refuses_the_background():
    result = bench_visible.measure("smoke")
    flat = result["flat_art"]
    assert flat["details"] >= 0.8 * (flat["shapes"] - 11)  # the spots on the body are details (some merge)
    assert result["large"]["background_s"] > 0  # (it raises if the click was not refused)
    glazed = result["glazed"]
    assert glazed["listed"] > glazed["shapes"] - glazed["glazes"]  # the glazes cut the tiles into more areas


def test_the_surface_benchmark_measures_a_form_a_relight_tones_and_a_job_at_smoke_size():
    """Every benchmark runs at smoke size in make test: one that no longer runs (this one once
    built its job's shades the way of a dataclass they no longer are) fails here, not in make bench."""
    result = bench_surface.measure("smoke")
    assert result["frames"] == bench_surface.FRAMES["smoke"]
    assert result["relight_s"] > 0
    assert result["first_s"] > 0
    assert "relight of a built form" in bench_surface.table(result)


def test_the_cast_shadow_benchmark_casts_on_the_backdrop_and_the_discs():
    result = bench_cast.measure("smoke")
    assert result["forms"] == bench_cast.FORMS
    assert result["receivers"] >= 5  # the backdrop and the discs drawn over by the next
    assert result["frame_s"] > 0
    assert "a relight (heights kept)" in bench_cast.table(result)


def test_the_whole_area_benchmark_relights_every_non_convex_area():
    result = bench_whole.measure("smoke")
    assert [r["name"] for r in result["rows"]] == list(bench_whole.SHAPES)
    assert all(r["lines"] >= 1 and r["relight_s"] > 0 for r in result["rows"])


def test_the_tracking_benchmark_matches_every_source_to_its_moved_area():
    result = bench_track.measure("smoke")
    assert result["areas"] == bench_track.SIZES["smoke"][0]
    assert result["right"] == result["shades"] == bench_track.SIZES["smoke"][1]
    assert result["shift"] is not None
    assert math.hypot(result["shift"][0] - bench_track.TRIM[0], result["shift"][1] - bench_track.TRIM[1]) < 10


def test_the_sweep_benchmark_runs_serial_and_on_two_processes():
    result = bench_sweep.measure("smoke")
    assert result["serial_s"] > 0
    assert result["pool_s"] > 0
    # 2 lights: one task a chunk of frames, and the last chunk one task a light
    assert result["tasks"] == len(frame_chunks(bench_sweep.SIZES["smoke"][1])) - 1 + 2
    (ceiling,) = result["pool_ceilings"]  # one round at the smallest size
    assert ceiling > 0
    assert result["pool_speedups"] == [pytest.approx(result["serial_s"] / result["pool_s"])]
    assert "the executor's ceiling" in bench_sweep.table(result)


@pytest.mark.timed  # compares times: run alone, not beside another test worker on 2 cores
def test_a_rebuild_and_a_relight_cost_less_than_a_first_shade():
    """What the benchmarks measure keeps its order: a rebuild of a shade (its area known) no
    more than its first build, a relight of a built surface less than building it, and a
    job's run more than its floor (reading and writing its frames)."""
    (row,) = bench_shade.measure("smoke")["rows"]
    assert row["rebuild_s"] <= row["first_s"] + 0.05
    surface = bench_surface.measure("smoke")
    assert surface["relight_s"] < surface["first_s"]
    job = bench_job.measure("smoke")
    assert job["run_s"] > job["floor_s"]  # a run does its floor's work and more


@pytest.mark.timed  # bounds a time ratio: run alone, not beside another test worker on 2 cores
def test_the_pool_ceiling_is_at_most_two_processes_and_never_a_stall():
    (ceiling,) = bench_sweep.measure("smoke")["pool_ceilings"]
    assert 0.5 < ceiling < 2.5  # 2 processes: at most about 2x, and never a stall


@pytest.mark.timed
def test_busy_tasks_last_about_as_long_as_asked():
    busy = bench_sweep.BusyTasks.lasting(0.02, 3)
    start = time.perf_counter()
    busy.serial()
    assert 0.02 < time.perf_counter() - start < 0.2  # 3 x 20 ms, on a machine that may be busy


@pytest.mark.timed  # starts each command as its own process, and bounds the times it measures
def test_the_startup_benchmark_times_each_command():
    result = bench_startup.measure("smoke")
    assert set(result["seconds"]) == {"--version", "--help", "shade --help", " ".join(bench_startup.SHADE)}
    assert all(0 < t < 5 for t in result["seconds"].values())


def test_the_measured_version_answer_meets_its_aim():
    assert json.loads(RESULTS.read_text())["startup"]["seconds"]["--version"] < bench_startup.AIM_S


def test_the_measured_nested_rings_cost_near_linearly():
    """Issue 24's aim, on the Speed page's stored numbers: 16 times the rings at most 32 times
    the cost (a change that makes the visible map quadratic again fails once re-measured)."""
    rings = json.loads(RESULTS.read_text())["visible"]["rings"]
    small, large = bench_visible.RINGS["full"]
    assert rings[str(large)] <= bench_visible.AIM_RINGS_RATIO * rings[str(small)]


def test_the_measured_surface_meets_issue_23s_aims():
    """The Speed page's stored numbers for the surface construction meet the aims it names (the
    tones' aside, which its prose says is not met): a bound on what ``make bench`` measured on
    this machine, which a change that makes a frame dearer than the chords' fails once
    re-measured."""
    surface = json.loads(RESULTS.read_text())["surface"]
    assert surface["first_s"] <= bench_surface.AIM_FIRST_MS / 1e3
    assert surface["relight_s"] <= bench_surface.AIM_RELIGHT_MS / 1e3
    assert surface["ten_s"] <= bench_surface.AIM_TEN_MS / 1e3
    assert surface["frame_s"]["surface"] <= surface["frame_s"]["chords"]


@pytest.mark.parametrize("name", sorted(BENCHMARKS))
def test_the_speed_pages_tables_are_what_make_bench_wrote(name):
    results = json.loads(RESULTS.read_text())
    section = marked_section(SPEED_PAGE.read_text(), name)
    assert section is not None, f"{SPEED_PAGE.name} lacks the <!-- bench:{name} --> section"
    assert section.group(2).rstrip("\n") == tables(results)[name], "run `make bench` to measure again"


def test_the_numbers_were_measured_on_this_projects_machine():
    assert json.loads(RESULTS.read_text())["machine"]["cores"] == 2


def test_the_studio_benchmark_relights_every_shade_here_and_on_every_core():
    result = bench_studio.measure("smoke")
    assert result["shades"] == bench_studio.SIZES["smoke"][0]
    assert result["here_ms"]["median"] > 0
    assert result["pool_ms"]["median"] > 0
    assert "not measured" in bench_studio.table(result)  # the page's row, not run at smoke size


@pytest.mark.process
def test_a_benchmark_measured_in_a_new_process_gives_what_it_gives_here():
    """A sweep's pool forks its workers from the process that measures it: after the other
    benchmarks that process is bigger, and the fork slower, than a command's would be."""
    apart = measured_apart("sweep", "smoke")
    assert set(apart) == set(bench_sweep.measure("smoke"))
    assert apart["tasks"] == len(frame_chunks(bench_sweep.SIZES["smoke"][1])) - 1 + 2


def test_an_update_measures_one_benchmark_and_rewrites_only_its_table(tmp_path, monkeypatch):
    """``python -m benchmarks.run --update startup``: that benchmark is measured again (here a
    stand-in, as the real one takes minutes), its stored result and table replaced and
    marked with the command and the day; every other table stays as stored."""
    from benchmarks import run

    readme, results = tmp_path / "benchmarks.md", tmp_path / "results.json"
    readme.write_text(SPEED_PAGE.read_text())
    results.write_text(RESULTS.read_text())
    stored = json.loads(RESULTS.read_text())
    new = stored["startup"] | {"seconds": {k: v / 2 for k, v in stored["startup"]["seconds"].items()}}
    monkeypatch.setattr(run, "SPEED_PAGE", readme)
    monkeypatch.setattr(run, "RESULTS", results)
    monkeypatch.setattr(run, "measured_apart", lambda name, size: new if (name, size) == ("startup", "full") else None)
    assert run.main(["--update", "startup"]) == 0
    written = json.loads(results.read_text())
    assert written["startup"]["seconds"] == new["seconds"]
    assert written["startup"]["by"] == "python -m benchmarks.run --update startup"
    assert {k: v for k, v in written.items() if k != "startup"} == {k: v for k, v in stored.items() if k != "startup"}
    section = marked_section(readme.read_text(), "startup")
    assert section is not None
    assert section.group(2).startswith("Measured by `python -m benchmarks.run --update startup` on ")
    assert f", on {written['startup']['date']};" in section.group(2)
    for name in BENCHMARKS:
        if name != "startup":
            before, after = marked_section(SPEED_PAGE.read_text(), name), marked_section(readme.read_text(), name)
            assert before is not None
            assert after is not None
            assert after.group(2) == before.group(2)
