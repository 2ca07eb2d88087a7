"""Hostile cases, CSV input (issue 11, "What to build" 5): strict about what is ambiguous (a
wrong cell count, duplicate columns, numbers in Python-only syntax, absurd cells), tolerant of
what spreadsheets write (a UTF-8 BOM, CRLF, an explicit empty or NaN optional cell). A
refusal names the file, the line and the column; what is accepted gives the same numbers as
the clean file. Both readers (sweeps: ``read_sweep_csv`` / ``fit-sdof``; measurements:
``read_measurements_csv`` / ``estimate-g``) get every case."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import gravpy

from _hostile import (
    FAST,
    MEASUREMENTS_CSV,
    SWEEP_CSV,
    Job,
    Outcome,
    assert_success,
    assert_user_error,
    run_all,
    strict_json,
    without_meta,
)

KINDS: dict[str, tuple[Callable[[Path], Any], Path, str, tuple[str, ...]]] = {
    # reader, clean text, the numeric column the cases spoil, the command that reads it
    "sweep": (gravpy.read_sweep_csv, SWEEP_CSV, "velocity_re", ("fit-sdof",)),
    "measurements": (gravpy.read_measurements_csv, MEASUREMENTS_CSV, "amplitude", ("estimate-g",)),
}

#: The line (1-based, header = 1) that the cases spoil.
LINE = 3


def _clean(kind: str) -> str:
    return KINDS[kind][1].read_text(encoding="utf-8").replace("\r\n", "\n")


def _set_cell(text: str, line: int, column: str, value: str) -> str:
    rows = text.splitlines()
    k = rows[0].split(",").index(column)
    cells = rows[line - 1].split(",")
    cells[k] = value
    rows[line - 1] = ",".join(cells)
    return "\n".join(rows) + "\n"


def _set_column(text: str, column: str, value: str) -> str:
    rows = text.splitlines()
    for line in range(2, len(rows) + 1):
        text = _set_cell(text, line, column, value)
    return text


def _drop_column(text: str, column: str) -> str:
    rows = [r.split(",") for r in text.splitlines()]
    k = rows[0].index(column)
    return "\n".join(",".join(c for i, c in enumerate(r) if i != k) for r in rows) + "\n"


def _extra_cell(text: str, line: int) -> str:
    rows = text.splitlines()
    rows[line - 1] += ",7"
    return "\n".join(rows) + "\n"


def _duplicate(text: str, column: str) -> str:
    rows = text.splitlines()
    return "\n".join([rows[0] + f",{column}"] + [r + ",0" for r in rows[1:]]) + "\n"


def _decimal_comma(text: str, line: int, column: str) -> str:
    rows = text.splitlines()
    k = rows[0].split(",").index(column)
    cells = rows[line - 1].split(",")
    cells[k] = cells[k].replace(".", ",", 1)
    rows[line - 1] = ",".join(cells)
    return "\n".join(rows) + "\n"


Spoil = Callable[[str, str], str]  # (clean text, the spoiled column) -> text

#: name -> (how to spoil the file, the column the error must name or None for a cell count).
REFUSED: dict[str, tuple[Spoil, "str | None"]] = {
    "extra-cell": (lambda t, c: _extra_cell(t, LINE), None),
    "missing-cell": (lambda t, c: "\n".join(t.splitlines()[: LINE - 1] + [t.splitlines()[LINE - 1].rsplit(",", 1)[0]] + t.splitlines()[LINE:]) + "\n", None),
    "decimal-comma": (lambda t, c: _decimal_comma(t, LINE, c), None),
    "duplicate-column": (lambda t, c: _duplicate(t, c), "COLUMN"),
    "underscore": (lambda t, c: _set_cell(t, LINE, c, "1_0e-9"), "COLUMN"),
    "hex": (lambda t, c: _set_cell(t, LINE, c, "0x10"), "COLUMN"),
    "200000-character-cell": (lambda t, c: _set_cell(t, LINE, c, "1" * 200_000), "COLUMN"),
    "arabic-indic-digits": (lambda t, c: _set_cell(t, LINE, c, "\u0661\u0660"), "COLUMN"),
    "fullwidth-digits": (lambda t, c: _set_cell(t, LINE, c, "\uff11\uff10"), "COLUMN"),
    "infinity": (lambda t, c: _set_cell(t, LINE, c, "Infinity"), "COLUMN"),
    "nan-in-a-required-column": (lambda t, c: _set_cell(t, LINE, c, "nan"), "COLUMN"),
    "empty-required-cell": (lambda t, c: _set_cell(t, LINE, c, ""), "COLUMN"),
    "overflow-1e999": (lambda t, c: _set_cell(t, LINE, c, "1e999"), "COLUMN"),
    "nul-byte": (lambda t, c: _set_cell(t, LINE, c, "1e-9\x00"), "COLUMN"),
    "unterminated-quote": (lambda t, c: _set_cell(t, LINE, c, '"1e-9'), None),
}

def _line(case: str) -> int:
    """The line the error must name (the header for a duplicate column)."""
    return 1 if case == "duplicate-column" else LINE


def _check_message(message: str, path: Path, case: str, column: str) -> None:
    assert path.name in message, f"the error does not name the file: {message!r}"
    assert re.search(rf"\bline {_line(case)}\b", message), f"the error does not name line {_line(case)}: {message!r}"
    named = REFUSED[case][1]
    if named is None:
        assert "column" in message, f"the error does not name a column: {message!r}"
    else:
        assert column in message, f"the error does not name column {column!r}: {message!r}"
    assert len(message) < 500, f"the error repeats the cell: {len(message)} characters"


API_REFUSED = [(kind, case) for kind in KINDS for case in REFUSED]


@pytest.mark.parametrize(("kind", "case"), API_REFUSED)
def test_the_reader_refuses_naming_file_line_and_column(kind: str, case: str, tmp_path: Path) -> None:
    reader, _, column, _ = KINDS[kind]
    path = tmp_path / f"{case}.csv"
    path.write_text(REFUSED[case][0](_clean(kind), column), encoding="utf-8", newline="")
    with pytest.raises(ValueError) as info:
        reader(path)
    _check_message(str(info.value), path, case, column)


def test_a_python_only_harmonic_is_refused(tmp_path: Path) -> None:
    # "2_0" reads as 20 in Python: a measurement at the wrong harmonic, silently.
    path = tmp_path / "h.csv"
    path.write_text(_set_cell(_clean("measurements"), LINE, "harmonic", "2_0"), encoding="utf-8")
    with pytest.raises(ValueError) as info:
        gravpy.read_measurements_csv(path)
    _check_message(str(info.value), path, "underscore", "harmonic")


#: The issue's cases, through the CLI too (one stderr line, exit 2).
CLI_REFUSED = ["extra-cell", "decimal-comma", "duplicate-column", "underscore", "hex", "200000-character-cell"]

#: Accepted and the same as the clean file: (how to change it, what the clean equivalent is).
Variant = Callable[[str], str]
ACCEPTED: dict[str, dict[str, tuple[Variant, Variant]]] = {
    "sweep": {
        "utf-8-bom": (lambda t: "\ufeff" + t, lambda t: t),
        "crlf": (lambda t: t.replace("\n", "\r\n"), lambda t: t),
        "bom-and-crlf": (lambda t: "\ufeff" + t.replace("\n", "\r\n"), lambda t: t),
        "cr-only": (lambda t: t.replace("\n", "\r"), lambda t: t),
        "empty-sigma-column": (lambda t: _set_column(t, "sigma", ""), lambda t: _drop_column(t, "sigma")),
        "nan-temperature-column": (lambda t: _set_column(t, "temperature", "nan"), lambda t: _drop_column(t, "temperature")),
        "NaN-pressure-column": (lambda t: _set_column(t, "pressure", "NaN"), lambda t: _drop_column(t, "pressure")),
        "comments-and-blank-lines": (lambda t: "# lock-in export\n\n" + t.replace("\n", "\n\n", 3), lambda t: t),
        "quoted-numbers": (lambda t: _set_cell(t, LINE, "velocity_re", '"' + t.splitlines()[LINE - 1].split(",")[1] + '"'), lambda t: t),
        "unknown-column": (lambda t: "\n".join(r + (",note" if i == 0 else ",x") for i, r in enumerate(t.splitlines())) + "\n", lambda t: t),
    },
    "measurements": {
        "utf-8-bom": (lambda t: "\ufeff" + t, lambda t: t),
        "crlf": (lambda t: t.replace("\n", "\r\n"), lambda t: t),
        "empty-phase-su-column": (lambda t: _set_column(t, "phase_deg_su", ""), lambda t: _drop_column(t, "phase_deg_su")),
        "nan-phase-su-column": (lambda t: _set_column(t, "phase_deg_su", "nan"), lambda t: _drop_column(t, "phase_deg_su")),
        "empty-correlation-column": (lambda t: _set_column(t, "amplitude_q_corr", ""), lambda t: _drop_column(t, "amplitude_q_corr")),
        "nan-d0-su-column": (lambda t: _set_column(t, "d0_su", "NaN"), lambda t: _drop_column(t, "d0_su")),
        "comments-and-blank-lines": (lambda t: "# campaign 1\n\n" + t, lambda t: t),
        "permuted-columns": (lambda t: _permute(t), lambda t: t),
    },
}


def _permute(text: str) -> str:
    rows = [r.split(",") for r in text.splitlines()]
    order = list(reversed(range(len(rows[0]))))
    return "\n".join(",".join(r[i] for i in order) for r in rows) + "\n"


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return a is not None and b is not None and np.array_equal(a, b, equal_nan=True)  # type: ignore[arg-type]
    return a == b


API_ACCEPTED = [(kind, case) for kind in ACCEPTED for case in ACCEPTED[kind]]


@pytest.mark.parametrize(("kind", "case"), API_ACCEPTED)
def test_the_reader_accepts_what_spreadsheets_write(kind: str, case: str, tmp_path: Path) -> None:
    reader = KINDS[kind][0]
    variant, equivalent = ACCEPTED[kind][case]
    clean = _clean(kind)
    a, b = tmp_path / "variant.csv", tmp_path / "clean.csv"
    a.write_text(variant(clean), encoding="utf-8", newline="")
    b.write_text(equivalent(clean), encoding="utf-8", newline="")
    got, want = reader(a), reader(b)
    if kind == "sweep":
        for f in dataclasses.fields(want):
            assert _same(getattr(got, f.name), getattr(want, f.name)), f.name
    else:
        assert len(got) == len(want)
        for m, n in zip(got, want):
            for f in dataclasses.fields(n):
                assert _same(getattr(m, f.name), getattr(n, f.name)), (f.name, getattr(m, f.name), getattr(n, f.name))


def test_one_empty_optional_cell_means_unknown_for_that_measurement(tmp_path: Path) -> None:
    path = tmp_path / "m.csv"
    path.write_text(_set_cell(_clean("measurements"), LINE, "phase_deg_su", ""), encoding="utf-8")
    got = gravpy.read_measurements_csv(path)
    want = gravpy.read_measurements_csv(MEASUREMENTS_CSV)
    assert math.isnan(got[LINE - 2].phase_deg_su)
    assert [m.phase_deg_su for i, m in enumerate(got) if i != LINE - 2] == [m.phase_deg_su for i, m in enumerate(want) if i != LINE - 2]


# --- through the CLI ----------------------------------------------------------------------------

CLI_ACCEPTED = [("sweep", "utf-8-bom"), ("sweep", "bom-and-crlf"), ("measurements", "utf-8-bom"), ("measurements", "empty-phase-su-column")]


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Outcome]:
    d = tmp_path_factory.mktemp("csv-cli")
    jobs: dict[str, Job] = {}
    for kind, (_, _, column, command) in KINDS.items():
        extra = FAST if kind == "measurements" else ()
        for case in CLI_REFUSED:
            name = f"{kind}-{case}.csv"
            (d / name).write_text(REFUSED[case][0](_clean(kind), column), encoding="utf-8", newline="")
            jobs[f"refused/{kind}/{case}"] = Job(args=(*command, name, *extra), cwd=d)
    for kind, case in CLI_ACCEPTED:
        name = f"{kind}-accepted-{case}.csv"
        variant, equivalent = ACCEPTED[kind][case]
        (d / name).write_text(variant(_clean(kind)), encoding="utf-8", newline="")
        (d / f"eq-{name}").write_text(equivalent(_clean(kind)), encoding="utf-8", newline="")
        extra = FAST if kind == "measurements" else ()
        jobs[f"accepted/{kind}/{case}"] = Job(args=(*KINDS[kind][3], name, "--json", *extra), cwd=d)
        jobs[f"equivalent/{kind}/{case}"] = Job(args=(*KINDS[kind][3], f"eq-{name}", "--json", *extra), cwd=d)
    return run_all(jobs)


@pytest.mark.parametrize(("kind", "case"), [(k, c) for k in KINDS for c in CLI_REFUSED])
def test_the_cli_refuses_a_bad_csv_in_one_line(kind: str, case: str, cli_runs: dict[str, Outcome]) -> None:
    o = cli_runs[f"refused/{kind}/{case}"]
    line = assert_user_error(o)
    _check_message(line, Path(f"{kind}-{case}.csv"), case, KINDS[kind][2])


@pytest.mark.parametrize(("kind", "case"), CLI_ACCEPTED)
def test_the_cli_accepts_a_spreadsheet_csv_with_the_same_result(kind: str, case: str, cli_runs: dict[str, Outcome]) -> None:
    o, ref = cli_runs[f"accepted/{kind}/{case}"], cli_runs[f"equivalent/{kind}/{case}"]
    assert_success(o)
    assert_success(ref)
    got, want = without_meta(strict_json(o.stdout)), without_meta(strict_json(ref.stdout))
    got.pop("file"), want.pop("file")
    if kind == "measurements":  # the label, config etc. are the same; the values must be
        for g, w in zip(got["measurements"], want["measurements"]):
            assert g == w
    assert got == want


# --- one absurd measurement (issue 23, item 4) --------------------------------------------------

#: A cell of one measurement that turned the whole campaign into "G = nan" with exit status 0,
#: and what the refusal must state of the allowed range.
OVERFLOWING: dict[str, tuple[str, str]] = {
    "amplitude-1e308": ("amplitude", "1e308"),
    "f0_hz-1e308": ("f0_hz", "1e308"),
    "amplitude_su-1e308": ("amplitude_su", "1e308"),
    "q-1e308": ("q", "1e308"),
    "q_su-1e308": ("q_su", "1e308"),
    "f0_hz_su-1e308": ("f0_hz_su", "1e308"),
}


@pytest.fixture(scope="module")
def overflow_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Outcome]:
    d = tmp_path_factory.mktemp("overflow")
    jobs = {}
    for case, (column, value) in OVERFLOWING.items():
        (d / f"{case}.csv").write_text(_set_cell(_clean("measurements"), LINE, column, value), encoding="utf-8")
        jobs[case] = Job(args=("estimate-g", f"{case}.csv", "--json", *FAST), cwd=d)
    return run_all(jobs)


@pytest.mark.parametrize("case", list(OVERFLOWING))
def test_one_overflowing_measurement_is_refused_naming_its_row_field_and_range(case: str, overflow_runs: dict[str, Outcome]) -> None:
    column, _ = OVERFLOWING[case]
    line = assert_user_error(overflow_runs[case], column, allowed=("at most",))
    assert f"measurement {LINE - 1}" in line, line
    assert "nan" not in line.lower(), line


@pytest.mark.parametrize("case", list(OVERFLOWING))
def test_the_api_refuses_an_overflowing_measurement(case: str) -> None:
    column, value = OVERFLOWING[case]
    m = gravpy.read_measurements_csv(MEASUREMENTS_CSV)[0]
    with pytest.raises(gravpy.errors.OutOfRangeError, match=f"^{column} = 1e\\+308 is not allowed: .*at most"):
        dataclasses.replace(m, **{column: float(value)})


def test_an_estimate_that_is_not_finite_is_an_error_not_a_result() -> None:
    """Whatever makes it so (here a tiny amplitude against its uncertainty, each within its
    range), G or its uncertainty never comes back NaN or infinite."""
    ms = gravpy.read_measurements_csv(MEASUREMENTS_CSV)[:3]
    bad = dataclasses.replace(ms[1], amplitude=1e-320, amplitude_su=1.0)
    with pytest.raises(gravpy.errors.NumericalError, match="measurement 2.*not a finite number"):
        gravpy.estimate_g([ms[0], bad, ms[2]], interpolation="exact",
                          resolution=gravpy.Resolution.default().replace(angles=16))
