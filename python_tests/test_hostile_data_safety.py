"""Hostile cases, data safety (issue 11, "What to build" 1): an ``--out`` that is one of the
command's inputs is refused and the input keeps its bytes; a write that fails (file-size
limit, read-only folder, missing folder) leaves the previous file byte for byte and no
temporary file; everything the project writes reads back."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import shutil
import textwrap
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import gravpy
from gravpy import Cylinder, Hole, PointBody, Setup

from _hostile import (
    FAST,
    MEASUREMENTS_CSV,
    SWEEP_CSV,
    Job,
    Outcome,
    assert_success,
    assert_unchanged,
    assert_user_error,
    run_all,
    snapshot,
    strict_json,
    without_meta,
)

#: What a previous good result looks like to the failed-write cases (any bytes will do: the
#: test is that they survive).
PREVIOUS = b'{"previous": "good result"}\n'


def _inputs(d: Path) -> None:
    """The inputs every case starts from: a sweep, measurements and the paper's setup."""
    shutil.copy(SWEEP_CSV, d / "sweep.csv")
    shutil.copy(MEASUREMENTS_CSV, d / "m.csv")
    (d / "s.toml").write_text(gravpy.paper_setup().to_toml(), encoding="utf-8")


def _link(d: Path, name: str, target: str) -> None:
    (d / name).symlink_to(target)


Prepare = Callable[[Path], Job]


def _job(*args: str) -> Prepare:
    return lambda d: Job(args=args, cwd=d)


def _with(setup: Callable[[Path], object], *args: str) -> Prepare:
    def prepare(d: Path) -> Job:
        setup(d)
        return Job(args=args, cwd=d)

    return prepare


def _run_cases(cases: dict[str, Prepare], base: Path) -> dict[str, tuple[Outcome, dict[str, Any], dict[str, Any], Path]]:
    jobs, before, dirs = {}, {}, {}
    for name, prepare in cases.items():
        d = base / name.replace("/", "__")
        d.mkdir()
        _inputs(d)
        jobs[name] = prepare(d)
        before[name] = snapshot(d)
        dirs[name] = d
    outcomes = run_all(jobs)
    for d in dirs.values():  # read-only folders back to writable, so pytest can clean up
        for p in [d, *d.rglob("*")]:
            if p.is_dir() and not p.is_symlink():
                p.chmod(0o755)
    return {n: (outcomes[n], before[n], snapshot(dirs[n]), dirs[n]) for n in cases}


# --- --out resolving to an input ------------------------------------------------------------

SAME_FILE: dict[str, Prepare] = {
    "fit-sdof/same-name": _job("fit-sdof", "sweep.csv", "--out", "sweep.csv"),
    "fit-sdof/dot-slash": _job("fit-sdof", "sweep.csv", "--out", "./sweep.csv"),
    "fit-sdof/dot-dot": _with(lambda d: (d / "sub").mkdir(), "fit-sdof", "sweep.csv", "--out", "sub/../sweep.csv"),
    "fit-sdof/absolute": lambda d: Job(args=("fit-sdof", "sweep.csv", "--out", str(d / "sweep.csv")), cwd=d),
    "fit-sdof/out-is-symlink": _with(lambda d: _link(d, "link.csv", "sweep.csv"), "fit-sdof", "sweep.csv", "--out", "link.csv"),
    "fit-sdof/input-is-symlink": _with(lambda d: _link(d, "link.csv", "sweep.csv"), "fit-sdof", "link.csv", "--out", "sweep.csv"),
    "fit-sdof/folder-symlink": _with(lambda d: _link(d, "here", "."), "fit-sdof", "sweep.csv", "--out", "here/sweep.csv"),
    "fit-sdof/hard-link": _with(lambda d: os.link(d / "sweep.csv", d / "hard.csv"), "fit-sdof", "sweep.csv", "--out", "hard.csv"),
    "fit-sdof/json-named-input": _with(lambda d: shutil.copy(d / "sweep.csv", d / "sweep.json"), "fit-sdof", "sweep.json", "--out", "sweep.json"),
    "estimate-g/same-name": _job("estimate-g", "m.csv", "--out", "m.csv", *FAST),
    "estimate-g/out-is-symlink": _with(lambda d: _link(d, "link.csv", "m.csv"), "estimate-g", "m.csv", "--out", "link.csv", *FAST),
    "estimate-g/setup-file": _with(lambda d: shutil.copy(d / "s.toml", d / "s.json"), "estimate-g", "m.csv", "--setup", "s.json", "--out", "s.json", *FAST),
    "force/setup-file": _with(lambda d: shutil.copy(d / "s.toml", d / "s.json"), "force", "--d0", "0.3", "--setup", "s.json", "--out", "s.json", *FAST),
    "table2/setup-file": _with(lambda d: shutil.copy(d / "s.toml", d / "s.csv"), "table2", "--d0-count", "3", "--setup", "s.csv", "--out", "./s.csv", *FAST),
    "force/setup-file-nc": _with(lambda d: shutil.copy(d / "s.toml", d / "s.nc"), "force", "--d0", "0.3", "--setup", "s.nc", "--out", "s.nc", *FAST),
    "estimate-g/out-is-symlink-nc": _with(lambda d: _link(d, "link.nc", "m.csv"), "estimate-g", "m.csv", "--out", "link.nc", *FAST),
    "setup/same-name": _job("setup", "--setup", "s.toml", "--out", "s.toml"),
    "setup/out-is-symlink": _with(lambda d: _link(d, "link.toml", "s.toml"), "setup", "--setup", "s.toml", "--out", "link.toml"),
    "setup/input-is-symlink": _with(lambda d: _link(d, "link.toml", "s.toml"), "setup", "--setup", "link.toml", "--out", "s.toml"),
    "setup/dump": _job("setup", "--setup", "s.toml", "--dump", "--out", "s.toml"),
    "plot-prediction/measurements": _job("plot", "prediction", "--measurements", "m.csv", "--samples", "2", "--out", "m.csv", *FAST),
    "plot-g-estimate/measurements": _job("plot", "g-estimate", "--measurements", "m.csv", "--out", "./m.csv", *FAST),
}


@pytest.fixture(scope="module")
def same_file_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    return _run_cases(SAME_FILE, tmp_path_factory.mktemp("same-file"))


@pytest.mark.parametrize("case", list(SAME_FILE))
def test_an_out_that_is_an_input_is_refused_and_the_input_is_intact(case: str, same_file_runs: dict[str, Any]) -> None:
    outcome, before, after, _ = same_file_runs[case]
    assert_user_error(outcome, "--out")
    assert_unchanged(before, after)  # the input's bytes, and no new or temporary file


# --- failed writes ------------------------------------------------------------------------------


def _previous(name: str) -> Callable[[Path], None]:
    def write(d: Path) -> None:
        target = d / name
        target.parent.mkdir(exist_ok=True)
        target.write_bytes(PREVIOUS)

    return write


def _limited(name: str, *args: str, limit: int = 256) -> Prepare:
    """The command writes ``name`` over a previous file, under a file-size limit it exceeds."""
    def prepare(d: Path) -> Job:
        _previous(name)(d)
        return Job(args=(*args, "--out", name), cwd=d, file_size_limit=limit)

    return prepare


def _read_only(name: str, *args: str) -> Prepare:
    """The command writes ``ro/name`` over a previous file in a folder it may not write."""
    def prepare(d: Path) -> Job:
        _previous(f"ro/{name}")(d)
        (d / "ro").chmod(0o555)
        return Job(args=(*args, "--out", f"ro/{name}"), cwd=d, obey_file_modes=True)

    return prepare


FAILED_WRITES: dict[str, Prepare] = {
    "fsize/fit-sdof-json": _limited("fit.json", "fit-sdof", "sweep.csv"),
    "fsize/fit-sdof-csv": _limited("fit.csv", "fit-sdof", "sweep.csv"),
    "fsize/table2-csv": _limited("t.csv", "table2", "--d0-count", "3", *FAST),
    "fsize/force-json": _limited("f.json", "force", "--d0", "0.3", *FAST),
    "fsize/estimate-g-json": _limited("g.json", "estimate-g", "m.csv", *FAST),
    "fsize/force-nc": _limited("f.nc", "force", "--d0", "0.3", *FAST),
    "fsize/table2-nc": _limited("t.nc", "table2", "--d0-count", "3", *FAST),
    "read-only/estimate-g-nc": _read_only("g.nc", "estimate-g", "m.csv", *FAST),
    "missing-folder/convergence-nc": _job("convergence", "--d0", "0.3", "--harmonic", "2", *FAST, "--out", "nowhere/c.nc"),
    "fsize/setup-toml": _limited("out.toml", "setup"),
    "fsize/plot-distance-csv": _limited("d.csv", "plot", "distance", "--d0-count", "3", *FAST),
    "fsize/plot-spectrum-png": _limited("s.png", "plot", "spectrum", "--max-harmonic", "4", *FAST, limit=4096),
    "read-only/fit-sdof-json": _read_only("fit.json", "fit-sdof", "sweep.csv"),
    "read-only/setup-toml": _read_only("out.toml", "setup"),
    "read-only/plot-spectrum-png": _read_only("s.png", "plot", "spectrum", "--max-harmonic", "4", *FAST),
    "missing-folder/fit-sdof": _job("fit-sdof", "sweep.csv", "--out", "nowhere/fit.json"),
    "missing-folder/setup-toml": _job("setup", "--out", "nowhere/out.toml"),
    "missing-folder/plot-png": _job("plot", "spectrum", "--max-harmonic", "4", *FAST, "--out", "nowhere/s.png"),
    "out-is-a-folder/fit-sdof": _with(lambda d: (d / "fit.json").mkdir(), "fit-sdof", "sweep.csv", "--out", "fit.json"),
    "failed-computation/fit-sdof": _with(
        lambda d: (_previous("fit.json")(d), (d / "bad.csv").write_text("frequency_hz,velocity_re\n1,2\n")),
        "fit-sdof", "bad.csv", "--out", "fit.json"),
}


@pytest.fixture(scope="module")
def failed_write_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    # Matplotlib's font cache, built on its first use, must not be what hits the size limit.
    prime = tmp_path_factory.mktemp("prime")
    run_all({0: Job(args=("plot", "spectrum", "--max-harmonic", "4", *FAST, "--out", "p.png"), cwd=prime)})
    return _run_cases(FAILED_WRITES, tmp_path_factory.mktemp("failed-writes"))


@pytest.mark.parametrize("case", list(FAILED_WRITES))
def test_a_failed_write_leaves_the_previous_file_and_no_temporary_file(case: str, failed_write_runs: dict[str, Any]) -> None:
    outcome, before, after, _ = failed_write_runs[case]
    assert_user_error(outcome, "--out" if not case.startswith("failed-computation") else "bad.csv")
    assert_unchanged(before, after)


# --- API writers under a failure --------------------------------------------------------------

WRITER_SCRIPT = textwrap.dedent(
    """
    import json, sys, gravpy
    data = gravpy.read_sweep_csv("sweep.csv")
    ms = gravpy.read_measurements_csv("m.csv")
    result = {}
    for kind, target in json.loads(sys.argv[1]).items():
        try:
            if kind == "sweep":
                gravpy.write_sweep_csv(data, target)
            elif kind == "measurements":
                gravpy.write_measurements_csv(ms, target)
            else:
                fig = gravpy.plots.spectrum_figure(max_harmonic=4)
                gravpy.plots.save_figure(fig, target)
            result[kind] = "wrote"
        except (OSError, ValueError) as e:
            result[kind] = "refused"
    print(json.dumps(result), flush=True)
    """
)

WRITERS = {"sweep": "w.csv", "measurements": "w.csv", "figure": "w.png"}
API_WRITERS = [f"{how}/{kind}" for how in ("fsize", "read-only") for kind in WRITERS]


@pytest.fixture(scope="module")
def api_writer_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """Each writer over a previous file, under a file-size limit or in a read-only folder."""
    base = tmp_path_factory.mktemp("api-writers")
    jobs, before, folders = {}, {}, {}
    for how in ("fsize", "read-only"):
        d = base / how
        d.mkdir()
        _inputs(d)
        targets = {}
        for kind, name in WRITERS.items():
            (d / kind).mkdir()
            (d / kind / name).write_bytes(PREVIOUS)
            targets[kind] = f"{kind}/{name}"
            folders[f"{how}/{kind}"] = d / kind
        if how == "read-only":
            for kind in WRITERS:
                (d / kind).chmod(0o555)
        for kind in WRITERS:
            before[f"{how}/{kind}"] = snapshot(d / kind)
        jobs[how] = Job(script=WRITER_SCRIPT, args=(json.dumps(targets),), cwd=d,
                        file_size_limit=2048 if how == "fsize" else None,
                        obey_file_modes=how == "read-only")
    outcomes = run_all(jobs)
    for f in folders.values():
        f.chmod(0o755)
    return {case: (outcomes[case.split("/")[0]], before[case], snapshot(folders[case])) for case in API_WRITERS}


@pytest.mark.parametrize("case", API_WRITERS)
def test_an_api_writer_that_fails_raises_and_leaves_the_previous_file(case: str, api_writer_runs: dict[str, Any]) -> None:
    outcome, before, after = api_writer_runs[case]
    assert outcome.returncode == 0 and "Traceback" not in outcome.stderr, outcome.describe()
    assert json.loads(outcome.stdout)[case.split("/")[1]] == "refused"
    assert_unchanged(before, after)


# --- round trips --------------------------------------------------------------------------------


def _same_measurement(a: gravpy.Measurement, b: gravpy.Measurement) -> bool:
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, float) and math.isnan(x):
            if not (isinstance(y, float) and math.isnan(y)):
                return False
        elif x != y:
            return False
    return True


def _measurement(**changes: Any) -> gravpy.Measurement:
    base = gravpy.read_measurements_csv(MEASUREMENTS_CSV)[0]
    return dataclasses.replace(base, **changes)


ROUND_TRIP_MEASUREMENTS = {
    "example-file": lambda: gravpy.read_measurements_csv(MEASUREMENTS_CSV),
    "unknown-phase-su": lambda: [gravpy.Measurement("CCW-CW", 2, 0.3, 2.8e-8, 29.0, 44674.0, 42.65, 5.8e-11, 154.0, 1.6e-6)],
    "unknown-phase-su-among-known": lambda: [_measurement(), _measurement(phase_deg_su=float("nan"), label="b")],
    "label-with-comma": lambda: [_measurement(label="run 3, second try")],
    "label-with-quotes": lambda: [_measurement(label='the "good" one')],
    "label-with-newline": lambda: [_measurement(label="first line\nsecond line")],
    "label-with-comment-line": lambda: [_measurement(label="note\n# not a comment")],
    "label-with-blank-line": lambda: [_measurement(label="a\n\nb")],
    "label-unicode": lambda: [_measurement(label="Ω-Messung µ±°")],
}


@pytest.mark.parametrize("case", list(ROUND_TRIP_MEASUREMENTS))
def test_written_measurements_read_back_identically(case: str, tmp_path: Path) -> None:
    ms = ROUND_TRIP_MEASUREMENTS[case]()
    path = tmp_path / "m.csv"
    gravpy.write_measurements_csv(ms, path)
    back = gravpy.read_measurements_csv(path)
    assert len(back) == len(ms)
    for a, b in zip(ms, back):
        assert _same_measurement(a, b), (a, b)


@pytest.mark.parametrize("optional", [(), ("sigma",), ("sigma", "temperature", "pressure")])
def test_written_sweeps_read_back_identically(optional: tuple[str, ...], tmp_path: Path) -> None:
    full = gravpy.read_sweep_csv(SWEEP_CSV)
    dropped: dict[str, Any] = {k: None for k in ("sigma", "temperature", "pressure") if k not in optional}
    data = dataclasses.replace(full, **dropped)
    path = tmp_path / "s.csv"
    gravpy.write_sweep_csv(data, path)
    back = gravpy.read_sweep_csv(path)
    np.testing.assert_array_equal(back.frequency, data.frequency)
    np.testing.assert_array_equal(back.velocity, data.velocity)
    for k in ("sigma", "temperature", "pressure"):
        if k in optional:
            np.testing.assert_array_equal(getattr(back, k), getattr(data, k))
        else:
            assert getattr(back, k) is None


def _custom_setup() -> Setup:
    s = gravpy.paper_setup()
    disc = Cylinder(0.05, 0.02, 2700.0, x=0.5, y=0.01, phase_offset_deg=12.5,
                    holes=(Hole(0.01, 0.03, 45.0, 7800.0), Hole(0.008, 0.03, 200.0)))
    points = PointBody((0.02, -0.01), (0.0, 0.015), (0.0, 0.001), (0.2, 0.3), x=0.85, z=0.002)
    return s.replace(bars=(dataclasses.replace(s.bars[0], phase_offset_deg=3.25),),
                     bodies=(disc, points), misalignment_deg=0.5)


def test_a_setup_with_bodies_round_trips_through_toml() -> None:
    s = _custom_setup()
    assert Setup.from_toml(s.to_toml()) == s


CLI_ROUND_TRIPS: dict[str, Prepare] = {
    "setup-dump-paper": _job("setup", "--dump", "--out", "out.toml"),
    "setup-dump-custom": _with(lambda d: (d / "c.toml").write_text(_custom_setup().to_toml(), encoding="utf-8"),
                               "setup", "--setup", "c.toml", "--out", "out.toml"),
    "setup-json": _job("setup", "--setup", "s.toml", "--out", "out.json"),
    "fit-sdof-json": _job("fit-sdof", "sweep.csv", "--json", "--out", "out.json"),
    "estimate-g-one-measurement-json": _with(
        lambda d: (d / "one.csv").write_text("\n".join((d / "m.csv").read_text().splitlines()[:2]) + "\n"),
        "estimate-g", "one.csv", "--json", "--out", "out.json", *FAST),
    "table2-csv": _job("table2", "--d0-count", "4", "--json", "--out", "out.csv", *FAST),
    "force-csv": _job("force", "--d0", "0.3", "--d0", "0.35", "--json", "--out", "out.csv", *FAST),
    "plot-distance-json": _job("plot", "distance", "--d0-count", "3", "--json", "--out", "out.json", *FAST),
}


@pytest.fixture(scope="module")
def round_trip_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    return _run_cases(CLI_ROUND_TRIPS, tmp_path_factory.mktemp("round-trips"))


def _csv_table(path: Path) -> list[dict[str, str]]:
    import csv

    lines = [line for line in path.read_text(encoding="utf-8").splitlines() if not line.startswith("#")]
    return list(csv.DictReader(lines))


@pytest.mark.parametrize("case", list(CLI_ROUND_TRIPS))
def test_what_the_cli_writes_reads_back(case: str, round_trip_runs: dict[str, Any]) -> None:
    outcome, before, after, d = round_trip_runs[case]
    assert_success(outcome)
    new = sorted(set(after) - set(before))
    assert len(new) == 1 and new[0].startswith("out."), new  # the result, no temporary file
    out = d / new[0]
    if case == "setup-dump-paper":
        assert gravpy.load_setup(out) == gravpy.paper_setup()
    elif case == "setup-dump-custom":
        assert gravpy.load_setup(out) == _custom_setup()
    elif case == "setup-json":
        assert Setup.from_dict(strict_json(out.read_text())["setup"]) == gravpy.paper_setup()
    elif out.suffix == ".json":
        written = strict_json(out.read_text(encoding="utf-8"))
        printed = strict_json(outcome.stdout)
        assert without_meta(written) == without_meta(printed)
    else:
        printed = strict_json(outcome.stdout)
        rows = _csv_table(out)
        table = printed["rows"] if "rows" in printed else printed["results"]
        assert len(rows) == len(table)
        for r, t in zip(rows, table):
            for k, v in t.items():
                if isinstance(v, float):
                    assert float(r[k]) == v, (k, r[k], v)
                else:
                    assert r[k] == str(v), (k, r[k], v)


def test_json_written_and_printed_agree_on_null(round_trip_runs: dict[str, Any]) -> None:
    # One measurement: the reduced chi^2 and the spread are undefined, and both say null.
    outcome, _, _, d = round_trip_runs["estimate-g-one-measurement-json"]
    printed = strict_json(outcome.stdout)
    written = json.loads((d / "out.json").read_text(encoding="utf-8"))
    assert printed["chi2_reduced"] is None and written["chi2_reduced"] is None


# --- small ones (issue 23, item 7) --------------------------------------------------------------

#: What an edited setup file holds before a second `setup --dump` (any bytes will do).
EDITED = b"# my edited setup\n"


def _edited(name: str) -> Callable[[Path], None]:
    return lambda d: (d / name).write_bytes(EDITED)


def _linked(name: str, target: str, content: "bytes | None" = PREVIOUS) -> Callable[[Path], None]:
    """``name`` a symlink to ``target`` (in a folder of its own), which holds ``content``
    (``None``: the link dangles)."""
    def make(d: Path) -> None:
        (d / "elsewhere").mkdir()
        if content is not None:
            (d / "elsewhere" / target).write_bytes(content)
        (d / name).symlink_to(Path("elsewhere") / target)

    return make


SMALL_ONES: dict[str, Prepare] = {
    "empty-out": _job("table2", "--d0-count", "3", "--out", "", *FAST),
    "blank-out": _job("force", "--d0", "0.3", "--out", " ", *FAST),
    "empty-scheduler": _job("uncertainty", "--samples", "2", "--d0", "0.3", "--scheduler", "", *FAST),
    "dump-over-an-edited-file": _with(_edited("my.toml"), "setup", "--dump", "--out", "my.toml"),
    "setup-over-an-existing-json": _with(_edited("my.json"), "setup", "--out", "my.json"),
    "dump-over-an-edited-file-forced": _with(_edited("my.toml"), "setup", "--dump", "--out", "my.toml", "--force"),
    "dump-to-a-new-file": _job("setup", "--dump", "--out", "my.toml"),
    "out-symlink-to-a-file": _with(_linked("link.json", "target.json"), "force", "--d0", "0.3", "--out", "link.json", *FAST),
    "out-dangling-symlink": _with(_linked("link.csv", "target.csv", None), "table2", "--d0-count", "3", "--out", "link.csv", *FAST),
}


@pytest.fixture(scope="module")
def small_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    return _run_cases(SMALL_ONES, tmp_path_factory.mktemp("small-ones"))


@pytest.mark.parametrize(("case", "option"), [("empty-out", "--out"), ("blank-out", "--out"),
                                              ("empty-scheduler", "--scheduler")])
def test_an_empty_out_or_scheduler_is_a_usage_error(case: str, option: str, small_runs: dict[str, Any]) -> None:
    outcome, before, after, _ = small_runs[case]
    assert_user_error(outcome, option)
    assert_unchanged(before, after)


@pytest.mark.parametrize("case", ["dump-over-an-edited-file", "setup-over-an-existing-json"])
def test_setup_refuses_to_overwrite_an_existing_file_without_force(case: str, small_runs: dict[str, Any]) -> None:
    outcome, before, after, _ = small_runs[case]
    assert_user_error(outcome, "--out", allowed=("--force",))
    assert_unchanged(before, after)


@pytest.mark.parametrize("case", ["dump-over-an-edited-file-forced", "dump-to-a-new-file"])
def test_setup_dump_writes_a_new_file_or_with_force_over_one(case: str, small_runs: dict[str, Any]) -> None:
    outcome, _, after, d = small_runs[case]
    assert_success(outcome)
    assert gravpy.load_setup(d / "my.toml") == gravpy.paper_setup()
    assert not [n for n in after if n.startswith(".")], after  # no temporary file left


@pytest.mark.parametrize(("case", "link", "target"), [("out-symlink-to-a-file", "link.json", "target.json"),
                                                      ("out-dangling-symlink", "link.csv", "target.csv")])
def test_an_out_symlink_is_written_through_to_its_target(case: str, link: str, target: str, small_runs: dict[str, Any]) -> None:
    """As editors do: the link stays a link to the same name, the file it names gets the
    results (atomically: no temporary file left beside the link or the target)."""
    outcome, before, after, d = small_runs[case]
    assert_success(outcome)
    assert after[link] == before[link] == ("symlink", str(Path("elsewhere") / target))
    written = (d / "elsewhere" / target).read_bytes()
    assert written != PREVIOUS and written.strip(), written[:200]
    if target.endswith(".json"):
        assert isinstance(json.loads(written), dict), written[:200]  # the whole result
    assert sorted(after) == sorted({*before, f"elsewhere/{target}"}), after
