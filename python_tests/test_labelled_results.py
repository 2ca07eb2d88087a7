"""Labelled results (issue 13 item 7): ``to_xarray()`` and ``to_dataframe()`` of the sweep, the
uncertainty studies, the G estimate, Table 2 and the convergence study; NetCDF files from the
API and from ``--out FILE.nc``; the one-line hint when xarray or pandas is missing.

Every value is checked against the result's own arrays by label (``.sel``), on grids whose
axes all differ in length, so that a mislabelled coordinate or a transposed dimension fails.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import gravpy
from gravpy import Resolution, Setup, UncertainInput
from gravpy._optional import MissingDependencyError

from _hostile import FAST, MEASUREMENTS_CSV

#: The fast resolutions here are for labels, not accuracy.
pytestmark = pytest.mark.filterwarnings("ignore::gravpy._engine.sweep.NumericalAccuracyWarning")

xr = pytest.importorskip("xarray")
pd = pytest.importorskip("pandas")

#: Three distances, three configurations, two harmonics: every axis of the grid differs.
D0 = [0.3, 0.35, 0.42]
CONFIGS = ["CW-CW", "CCW-CW", "CCW-off"]
HARMONICS = [4, 2]  # not sorted: labels must follow the result, not an order


@pytest.fixture(scope="module")
def fast() -> Resolution:
    return Resolution.default().replace(angles=16)


@pytest.fixture(scope="module")
def result() -> gravpy.SweepResult:
    return gravpy.sweep(d0=D0, configs=CONFIGS, harmonics=HARMONICS)


def _cells(r: Any) -> list[tuple[int, int, int, str, int, float]]:
    return [(i, j, k, c, int(n), float(d)) for i, c in enumerate(r.configs)
            for j, n in enumerate(r.harmonics) for k, d in enumerate(r.d0)]


#: Variables whose unit differs from element to element (named by another variable): no
#: ``units`` attribute, as CF has no per-element unit and a placeholder is not a unit.
MIXED_UNITS = {"input_standard_uncertainty": "input_units"}


def _assert_units(ds: Any) -> None:
    for name, var in {**ds.data_vars, **ds.coords}.items():
        if name in MIXED_UNITS:
            assert "units" not in var.attrs and MIXED_UNITS[name] in var.attrs["long_name"], name
        else:
            assert var.attrs.get("units"), name
        assert var.attrs.get("long_name"), name
    # Every dimension is used by a data variable (a coordinate alone is not a use).
    used = {d for v in ds.data_vars.values() for d in v.dims}
    assert set(ds.dims) <= used, set(ds.dims) - used


def _assert_provenance(ds_attrs: Any, setup: Setup, resolution: Resolution) -> None:
    assert ds_attrs["gravpy_version"] == gravpy.__version__
    assert Setup.from_dict(json.loads(ds_attrs["setup"])) == setup
    assert Resolution.from_dict(json.loads(ds_attrs["resolution"])) == resolution


def _netcdf_round_trip(ds: Any, path: Path) -> Any:
    ds.to_netcdf(path, engine="scipy")
    with xr.open_dataset(path, engine="scipy") as back:
        back.load()
    xr.testing.assert_identical(back, ds)
    return back


# --- SweepResult ------------------------------------------------------------------------------


def test_sweep_cells_by_label(result: gravpy.SweepResult) -> None:
    ds = result.to_xarray()
    assert ds.gamma.dims == ("config", "harmonic", "d0")
    assert list(ds.config.values) == CONFIGS and list(ds.harmonic.values) == HARMONICS
    np.testing.assert_array_equal(ds.d0.values, D0)
    for i, j, k, c, n, d in _cells(result):
        cell = {"config": c, "harmonic": n, "d0": d}
        assert complex(ds.gamma.sel(cell)) == result.gamma[i, j, k]
        assert complex(ds.coefficient.sel(cell)) == result.coefficient[i, j, k]
        assert complex(ds.velocity.sel(cell)) == result.velocity[i, j, k]
        assert float(ds.force_phase_deg.sel(cell)) == np.degrees(result.force_phase[i, j, k])
        assert float(ds.gamma_error.sel(cell)) == result.gamma_error[i, j, k]
        assert float(ds.static_force.sel(config=c, d0=d)) == result.static_force[i, k]
    # (distance, rotor, rotor harmonic): rotor 1's harmonic 2 at the second distance.
    assert ds.bar_coefficients.dims == ("d0", "rotor", "rotor_harmonic")
    assert complex(ds.bar_coefficients.sel(d0=0.35, rotor=1, rotor_harmonic=2)) == result.bar_coefficients[1, 1, 2]
    assert ds.sizes["rotor_harmonic"] == result.resolution.angles // 2 + 1


def test_sweep_units_and_provenance(result: gravpy.SweepResult) -> None:
    ds = result.to_xarray()
    _assert_units(ds)
    assert ds.gamma.attrs["units"] == "kg m-2" and ds.d0.attrs["units"] == "m"
    assert ds.velocity.attrs["units"] == "m s-1" and ds.power.attrs["units"] == "W"
    # The phase in degrees, under the name of the JSON record and the DataFrame column.
    assert "force_phase" not in ds and ds.force_phase_deg.attrs["units"] == "degree"
    assert "force_phase_deg" in result.records()[0]
    _assert_provenance(ds.attrs, result.setup, result.resolution)
    assert ds.attrs["detector_mode"] == "bending1"


def test_sweep_netcdf_round_trip(result: gravpy.SweepResult, tmp_path: Path) -> None:
    ds = result.to_xarray(split_complex=True)
    assert not any(np.iscomplexobj(v.values) for v in ds.data_vars.values())
    back = _netcdf_round_trip(ds, tmp_path / "sweep.nc")
    np.testing.assert_array_equal(back.gamma_real + 1j * back.gamma_imag, result.gamma)
    assert back.gamma_imag.attrs["units"] == "kg m-2" and back.gamma_imag.attrs["complex_part"] == "imag"
    _assert_provenance(back.attrs, result.setup, result.resolution)


def test_write_netcdf_refuses_what_is_not_a_dataset_and_names_path(result: gravpy.SweepResult,
                                                                   tmp_path: Path) -> None:
    from gravpy.errors import ArgumentTypeError, OutputFileError
    from gravpy.io import write_netcdf

    with pytest.raises(ArgumentTypeError, match="dataset = dict is not allowed: it must be an xarray.Dataset"):
        write_netcdf(tmp_path / "r.nc", {"a": 1})
    ds = result.to_xarray()
    missing = tmp_path / "no" / "r.nc"
    with pytest.raises(OutputFileError) as caught:
        write_netcdf(str(missing), ds)
    assert str(caught.value).startswith(f"path {missing}: cannot write it") and "--out" not in str(caught.value)
    with pytest.raises(OutputFileError, match="path .*: is a folder, not a file"):
        write_netcdf(tmp_path, ds)
    write_netcdf(tmp_path / "r.nc", ds)  # a Path works, and the file reads back
    with xr.open_dataset(tmp_path / "r.nc", engine="scipy") as back:
        np.testing.assert_array_equal(back.gamma_real + 1j * back.gamma_imag, result.gamma)


def test_sweep_dataframe_is_the_records(result: gravpy.SweepResult) -> None:
    df = result.to_dataframe()
    assert len(df) == len(CONFIGS) * len(HARMONICS) * len(D0)
    assert list(df.columns) == list(result.records()[0])
    for i, j, k, c, n, d in _cells(result):
        row = df[(df.config == c) & (df.harmonic == n) & (df.d0 == d)]
        assert len(row) == 1
        assert row.gamma_abs.item() == abs(result.gamma[i, j, k])
        assert row.force_amplitude.item() == result.force_amplitude[i, j, k]
        assert row.force_phase_deg.item() == float(result.to_xarray().force_phase_deg.sel(config=c, harmonic=n, d0=d))
    _assert_provenance(df.attrs, result.setup, result.resolution)


# --- Table 2 and the convergence study ----------------------------------------------------------


def test_table2_converts_as_a_whole_and_stays_a_list(fast: Resolution, tmp_path: Path) -> None:
    d0 = [0.3, 0.34, 0.38, 0.42]
    t = gravpy.table2(d0=d0, resolution=fast, configs=CONFIGS, harmonics=HARMONICS)
    assert isinstance(t, list) and all(isinstance(r, gravpy.Table2Row) for r in t)
    assert t == list(t) and len(t) == len(CONFIGS) * len(HARMONICS)
    ds = t.to_xarray()
    assert ds.exponent.dims == ("config", "harmonic")
    for r in t:
        cell = {"config": r.config, "harmonic": r.harmonic}
        assert float(ds.exponent.sel(cell)) == r.exponent
        assert float(ds.gamma.sel(cell)) == r.gamma and float(ds.r2.sel(cell)) == r.r2
        assert float(ds.paper_exponent.sel(cell)) == gravpy.PAPER_TABLE2[(r.config, r.harmonic)]
    # No d0 dimension (no variable runs over it): the distances of the fit are an attribute.
    assert "d0" not in ds.dims and "d0" not in ds.coords
    assert json.loads(ds.attrs["d0_m"]) == [float(d) for d in d0]
    _assert_units(ds)
    _assert_provenance(ds.attrs, gravpy.paper_setup(), fast)
    assert ds.attrs["fit_method"] == "nonlinear"
    _netcdf_round_trip(ds, tmp_path / "t.nc")
    df = t.to_dataframe()
    assert df.to_dict("records") == [{"config": r.config, "harmonic": r.harmonic, "exponent": r.exponent,
                                      "gamma": r.gamma, "r2": r.r2} for r in t]


def test_convergence_study_converts_as_a_whole(fast: Resolution, tmp_path: Path) -> None:
    study = gravpy.convergence_study(d0=[0.3], harmonics=[2], configs=["CW-CCW"], resolution=fast)
    assert isinstance(study, list) and isinstance(study[0], gravpy.ConvergenceRow)
    ds = study.to_xarray()
    # One name, "axis", in the Dataset, the DataFrame and the rows.
    assert ds.max_rel_change.dims == ("axis",)
    for row in study:
        assert float(ds.max_rel_change.sel(axis=row.axis)) == row.max_rel_change
    assert study.to_dataframe().axis.tolist() == list(ds.axis.values)
    _assert_units(ds)
    _assert_provenance(ds.attrs, gravpy.paper_setup(), fast)
    assert json.loads(ds.attrs["configs"]) == ["CW-CCW"] and json.loads(ds.attrs["d0_m"]) == [0.3]
    _netcdf_round_trip(ds, tmp_path / "c.nc")
    assert study.to_dataframe().max_rel_change.tolist() == [r.max_rel_change for r in study]


# --- the uncertainty studies and the G estimate ----------------------------------------------------


def test_qmc_uncertainty_by_label(fast: Resolution, tmp_path: Path) -> None:
    u = gravpy.model_uncertainty(d0=D0[:2], configs=["CW-CCW", "CCW-CCW", "CW-CW"], samples=4,
                                 resolution=fast)
    ds = u.to_xarray()
    assert ds.gamma_samples.dims == ("sample", "config", "harmonic", "d0")
    assert ds.abs_shares.dims == ("input", "config", "harmonic", "d0")
    x = u.input_names.index("bars[1].x")
    for i, j, k, c, n, d in _cells(u):
        cell = {"config": c, "harmonic": n, "d0": d}
        assert complex(ds.gamma_samples.sel(sample=2, **cell)) == u.gamma_samples[2, i, j, k]
        assert float(ds.gamma_rel_su.sel(cell)) == u.gamma_rel_su[i, j, k]
        assert float(ds.abs_shares.sel(input="bars[1].x", **cell)) == u.abs_shares[x, i, j, k]
    assert float(ds.deviates.sel(sample=3, input="bars[1].x")) == u.deviates[3, x]
    units = dict(zip(ds.input.values, ds.input_units.values))
    assert (units["bars[0].mass"], units["bars[0].length"], units["misalignment_deg"]) == ("kg", "m", "degree")
    _assert_units(ds)
    _assert_provenance(ds.attrs, gravpy.paper_setup(), fast)
    assert (ds.attrs["samples"], ds.attrs["seed"]) == (4, 0)
    _netcdf_round_trip(u.to_xarray(split_complex=True), tmp_path / "u.nc")
    assert u.to_dataframe().to_dict("records") == u.records()


def test_linear_uncertainty_by_label(fast: Resolution, tmp_path: Path) -> None:
    inputs = [UncertainInput("bars[0].x", 2e-4, "centre"), UncertainInput("detector.mass", 1e-4, "mass")]
    lin = gravpy.linear_uncertainty(d0=D0, configs=["CW-CCW", "CCW-CCW"], inputs=inputs, resolution=fast)
    ds = lin.to_xarray()
    for i, j, k, c, n, d in _cells(lin):
        cell = {"config": c, "harmonic": n, "d0": d}
        assert float(ds.abs_sensitivity.sel(input="detector.mass", **cell)) == lin.abs_sensitivity[1, i, j, k]
        assert float(ds.phase_contribution.sel(input="bars[0].x", **cell)) == lin.phase_contribution[0, i, j, k]
        assert complex(ds.nominal.sel(cell)) == lin.nominal[i, j, k]
    assert list(ds.input_group.values) == ["centre", "mass"]
    _assert_units(ds)
    _assert_provenance(ds.attrs, gravpy.paper_setup(), fast)
    _netcdf_round_trip(lin.to_xarray(split_complex=True), tmp_path / "l.nc")


def test_g_estimate_by_measurement(fast: Resolution, tmp_path: Path) -> None:
    ms = gravpy.read_measurements_csv(MEASUREMENTS_CSV)
    e = gravpy.estimate_g(ms, resolution=fast)
    ds = e.to_xarray()
    assert ds.sizes["measurement"] == len(ms)
    for k, v in enumerate(e.values):
        one = ds.isel(measurement=k)
        assert str(one.label.values) == v.measurement.label and str(one.config.values) == v.measurement.config
        assert float(one.g_single) == v.g and float(one.d0) == v.measurement.d0
        assert float(one.exponent) == v.exponent and float(one.q) == v.measurement.q
    assert float(ds.g) == e.g and float(ds.g_su) == e.combined and float(ds.band_low) == e.band[0]
    assert ds.g.attrs["units"] == "m3 kg-1 s-2"
    _assert_units(ds)
    _assert_provenance(ds.attrs, gravpy.paper_setup(), fast)
    _netcdf_round_trip(ds, tmp_path / "g.nc")
    df = e.to_dataframe()
    assert df.to_dict("records") == [v.to_dict() for v in e.values]
    assert df.attrs["g"] == e.g


# --- missing extras ---------------------------------------------------------------------------


def _hide(monkeypatch: pytest.MonkeyPatch, module: str) -> None:
    for name in list(sys.modules):
        if name.split(".")[0] == module:
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, module, None)


def test_without_xarray_to_xarray_gives_the_hint(result: gravpy.SweepResult, monkeypatch: pytest.MonkeyPatch) -> None:
    _hide(monkeypatch, "xarray")
    with pytest.raises(MissingDependencyError) as info:
        result.to_xarray()
    assert str(info.value) == 'to_xarray() needs xarray: pip install xarray (in a gravpy checkout: pip install ".[xarray]")'
    assert isinstance(info.value, ImportError) and info.value.extra == "xarray"
    result.to_dataframe()  # pandas alone is enough for a DataFrame


def test_without_pandas_to_dataframe_gives_the_hint(result: gravpy.SweepResult, monkeypatch: pytest.MonkeyPatch) -> None:
    _hide(monkeypatch, "pandas")
    with pytest.raises(MissingDependencyError, match=re.escape(
            'to_dataframe() needs pandas: pip install pandas (in a gravpy checkout: pip install ".[pandas]")')):
        result.to_dataframe()


def test_import_gravpy_imports_neither_xarray_nor_pandas() -> None:
    code = ("import sys, gravpy, gravpy.cli; gravpy.SweepResult; gravpy.Table2; gravpy.GEstimate\n"
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'xarray', 'pandas'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "[]", out.stderr


# --- the command line ---------------------------------------------------------------------------


def _gravpy(*args: str, cwd: Path, hide: str = "") -> subprocess.CompletedProcess[str]:
    code = ("import sys\nfor m in filter(None, sys.argv[1].split(',')):\n    sys.modules[m] = None\n"
            "from gravpy.cli import main\nsys.exit(main(sys.argv[2:]))\n")
    return subprocess.run([sys.executable, "-c", code, hide, *args], capture_output=True, text=True,
                          timeout=120, cwd=cwd, stdin=subprocess.DEVNULL)


def test_cli_force_out_nc_reads_back_as_the_json(tmp_path: Path) -> None:
    args = ("force", "--d0", "0.3", "--d0", "0.42", "--config", "CW-CCW", "--config", "CCW-off",
            "--harmonic", "4", "--harmonic", "2", *FAST)
    p = _gravpy(*args, "--json", "--out", "f.nc", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    records = json.loads(p.stdout)["results"]
    with xr.open_dataset(tmp_path / "f.nc", engine="scipy") as ds:
        for r in records:
            cell = {"config": r["config"], "harmonic": r["harmonic"], "d0": r["d0"]}
            gamma = complex(ds.gamma_real.sel(cell) + 1j * ds.gamma_imag.sel(cell))
            assert abs(gamma) == pytest.approx(r["gamma_abs"], rel=1e-15)
            assert float(ds.force_amplitude.sel(cell)) == r["force_amplitude"]
        assert ds.attrs["command"].startswith("gravpy force --d0 0.3")
        assert json.loads(ds.attrs["setup"]) == gravpy.paper_setup().to_dict()
    assert sorted(q.name for q in tmp_path.iterdir()) == ["f.nc"]  # no temporary file left


@pytest.mark.parametrize("args", [
    ("table2", "--d0-count", "3", *FAST),
    ("convergence", "--d0", "0.3", "--harmonic", "2", "--config", "CW-CCW", *FAST),
    ("uncertainty", "--samples", "2", "--d0", "0.3", "--config", "CW-CCW", *FAST),
    ("uncertainty", "--method", "linear", "--d0", "0.3", "--config", "CW-CCW", *FAST),
    ("estimate-g", str(MEASUREMENTS_CSV), *FAST),
])
def test_cli_out_nc_of_every_labelled_command(args: tuple[str, ...], tmp_path: Path) -> None:
    p = _gravpy(*args, "--out", "r.nc", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    with xr.open_dataset(tmp_path / "r.nc", engine="scipy") as ds:
        assert ds.attrs["gravpy_version"] == gravpy.__version__
        assert ds.attrs["command"].startswith(f"gravpy {args[0]}")
        _assert_units(ds)


def test_cli_without_xarray_is_one_line_exit_2_before_any_work(tmp_path: Path) -> None:
    # 400 distances at the default resolution would take minutes: the check comes first.
    p = _gravpy("table2", "--d0-count", "400", "--out", "t.nc", cwd=tmp_path, hide="xarray")
    assert (p.returncode, p.stdout) == (2, "")
    assert p.stderr == 'gravpy: error: NetCDF output needs xarray: pip install xarray (in a gravpy checkout: pip install ".[xarray]")\n'
    assert not list(tmp_path.iterdir())


def test_cli_nc_only_where_the_result_is_labelled(tmp_path: Path) -> None:
    p = _gravpy("spectrum", "--out", "s.nc", cwd=tmp_path)
    assert p.returncode == 2
    assert p.stderr == "gravpy: error: --out s.nc: the file must end in .json or .csv for `spectrum`\n"
    assert not list(tmp_path.iterdir())
