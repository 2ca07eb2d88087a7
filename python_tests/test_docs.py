"""Documentation that cannot drift (issue 7): the generated setup-file reference, the setup
template, results kept as CSV/JSON, the README's promises and the public docstrings."""

from __future__ import annotations

import copy
import csv
import dataclasses
import inspect
import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import gravpy
from gravpy import _gravpy, plots
from gravpy._engine import schema
from gravpy.io import setup_template
from gravpy.cli import main

ROOT = Path(__file__).resolve().parent.parent


def test_generated_docs_are_up_to_date() -> None:
    p = subprocess.run([sys.executable, str(ROOT / "scripts" / "gen_docs.py"), "--check"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr


@pytest.mark.parametrize("table", schema.TABLES, ids=lambda t: t.header or "top")
def test_field_table_names_exactly_the_dataclass_fields(table: schema.Table) -> None:
    cls = table.cls if table.cls is not None else gravpy.Setup
    names = [f.name for f in table.fields if f.name != "kind"]
    fields = [f.name for f in dataclasses.fields(cls)]
    if table.cls is None:  # the top level: the tables are documented on their own
        fields = [f for f in fields if f not in ("detector", "bars", "bodies", "yukawa")]
    assert sorted(names) == sorted(fields)
    for f, default in schema.table_fields(table):
        assert f.unit and f.description
        # Required in the table exactly when the dataclass has no default.
        assert f.required == (default is dataclasses.MISSING) or f.name == "kind"


def test_rust_schema_accepts_every_documented_key() -> None:
    """A setup using every key of every table validates (unknown keys would be errors)."""
    d = gravpy.paper_setup().to_dict()
    bar = {f.name: d["bars"][0].get(f.name, 0.0) for f in schema.TABLES[2].fields}
    d["bars"] = [bar, {**bar, "x": 0.9}]
    d["detector"] = {f.name: d["detector"].get(f.name) for f in schema.TABLES[1].fields
                     if d["detector"].get(f.name) is not None}
    cyl = {"kind": "cylinder", "radius": 0.05, "height": 0.02, "density": 1000.0, "x": 0.5,
           "y": 0.2, "z": 0.0, "phase_offset_deg": 0.0, "inner_radius": 0.01,
           "holes": [{"radius": 0.005, "distance": 0.03, "angle_deg": 10.0, "fill_density": 0.0}]}
    pts = {"kind": "points", "x_points": [0.01], "y_points": [0.0], "z_points": [0.0],
           "masses": [0.1], "x": 0.5, "y": 0.5, "z": 0.0, "phase_offset_deg": 0.0}
    assert set(cyl) == {f.name for f in schema.TABLES[3].fields}
    assert set(cyl["holes"][0]) == {f.name for f in schema.TABLES[4].fields}
    assert set(pts) == {f.name for f in schema.TABLES[5].fields}
    d["bodies"] = [cyl, pts]
    yukawa = {"alpha": 0.5, "range": 0.1}
    assert set(yukawa) == {f.name for f in schema.TABLES[6].fields}
    d["yukawa"] = yukawa
    _gravpy.validate_setup(d)
    alt = dict(d["detector"])
    alt.pop("bending_stiffness")
    alt["youngs_modulus"] = 107.4e9
    _gravpy.validate_setup({**d, "detector": alt})


def _general_setup() -> gravpy.Setup:
    """The paper's first bar, a cylinder with a hole and a point body: every table of a file."""
    paper = gravpy.paper_setup()
    cylinder = gravpy.Cylinder(radius=0.05, height=0.02, density=19250.0, x=1.4, inner_radius=0.01,
                               holes=(gravpy.Hole(0.01, 0.03, 30.0),))
    points = gravpy.PointBody([0.01], [0.0], [0.0], [0.1], x=2.0, y=0.4)
    return paper.replace(bars=paper.bars[:1], bodies=(cylinder, points),
                         yukawa=gravpy.Yukawa(alpha=0.5, range=0.1))


_TEST_MASS_TABLES = ('[detector] kind = "test-mass"', '[[bodies]] kind = "sector"', '[[bodies]] kind = "parts"')


def _test_mass_setup(key: str) -> dict[str, Any]:
    """A test-mass setup dict with a sector and a rotor of parts: every test-mass table; the
    test mass a cuboid where ``key`` is one of a cuboid's own, else a cylinder with flats."""
    if key in ("width", "height"):
        tm = gravpy.TestMass("cuboid", 5.0, length=0.1, width=0.1, height=0.1)
    else:
        tm = gravpy.TestMass("cylinder", 5.0, radius=0.1, length=0.1, flat_width=0.05)
    sector = gravpy.Sector(radius=0.1, opening_angle_deg=45.0, height=0.02, density=2800.0, x=1.0,
                           inner_radius=0.02)
    rotor = gravpy.Rotor(parts=(gravpy.Cylinder(radius=0.01, height=0.02, density=19000.0, x=0.05),), x=-1.0)
    return gravpy.TestMassSetup(tm, (sector, rotor)).to_dict()


def _slot(d: dict[str, Any], header: str) -> tuple[dict[str, Any], str]:
    """The dict of one table of the setup dict ``d``, and how validation names it."""
    if header in _TEST_MASS_TABLES:
        return {_TEST_MASS_TABLES[0]: (d["detector"], "detector."),
                _TEST_MASS_TABLES[1]: (d["bodies"][0], "bodies[0]."),
                _TEST_MASS_TABLES[2]: (d["bodies"][1], "bodies[1].")}[header]
    return {
        "": (d, ""),
        "[detector]": (d["detector"], "detector."),
        "[[bars]]": (d["bars"][0], "bars[0]."),
        '[[bodies]] kind = "cylinder"': (d["bodies"][0], "bodies[0]."),
        "[[bodies.holes]]": (d["bodies"][0]["holes"][0], "bodies[0].holes[0]."),
        '[[bodies]] kind = "points"': (d["bodies"][1], "bodies[1]."),
        "[yukawa]": (d["yukawa"], "yukawa."),
    }[header]


def test_schema_ranges_are_what_validation_checks() -> None:
    """At each bound of the schema's ``allowed`` column: an exclusive bound is refused, naming
    the key; an inclusive one is accepted. So the generated reference states the real ranges."""
    checked = 0
    for table in schema.TABLES:
        for f in table.fields:
            bounds = [b.split() for b in f.allowed.removeprefix("each ").split(", ")
                      if b.split()[:1] in ([">"], [">="], ["<"], ["<="])]
            for op, number in bounds:
                d = (_test_mass_setup(f.name) if table.header in _TEST_MASS_TABLES
                     else copy.deepcopy(_general_setup().to_dict()))
                part, prefix = _slot(d, table.header)
                if f.name in ("bending_stiffness", "youngs_modulus"):  # give only the one
                    part.pop("bending_stiffness", None)
                    part.pop("youngs_modulus", None)
                value = float(number)
                part[f.name] = [value] if f.allowed.startswith("each ") else value
                if op in (">", "<"):
                    with pytest.raises(ValueError, match=re.escape(prefix + f.name)):
                        _gravpy.validate_setup(d)
                else:
                    _gravpy.validate_setup(d)
                checked += 1
    assert checked >= 22  # every bound of today's schema (3 top-level, 8 detector, 4 bar, 7 body)


def test_schema_defaults_are_the_dataclass_defaults() -> None:
    for table in schema.TABLES:
        definition = [v for v in [schema.SCHEMA, *schema.SCHEMA["$defs"].values()]
                      if table.header.startswith(v["x-table"]) and (v["x-table"] or not table.header)]
        properties = definition[0]["properties"]
        for f, default in schema.table_fields(table):
            # A [detector] without `kind` is a beam: the schema's default, no dataclass field.
            if "default" in properties[f.name] and f.name != "kind":
                assert properties[f.name]["default"] == default, (table.header, f.name)


def test_setup_dump_round_trips(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["setup", "--dump"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("# The paper's setup")
    assert "# m; size along x, the beam's or the test mass's axis (required)" in text
    assert "# youngs_modulus = 1.07" in text  # the alternative, commented out
    assert gravpy.Setup.from_toml(text) == gravpy.paper_setup()
    out = tmp_path / "mine.toml"
    assert main(["setup", "--dump", "--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == text
    assert gravpy.load_setup(out) == gravpy.paper_setup()
    # A dumped file is a valid --setup for every command.
    assert main(["setup", "--setup", str(out)]) == 0
    assert "valid" in capsys.readouterr().out


def test_setup_template_round_trips_general_setups() -> None:
    paper = gravpy.paper_setup()
    mine = paper.replace(
        bars=(dataclasses.replace(paper.bars[0], z=0.001, phase_offset_deg=0.1, eccentricity_x=1e-6),),
        misalignment_deg=0.03,
        gravitational_constant=6.674e-11,
        detector=dataclasses.replace(paper.detector, bending_stiffness=None, youngs_modulus=107.4e9,
                                     resonance_frequency=None),
        bodies=(gravpy.Cylinder(radius=0.08, height=0.02, density=19250.0, x=0.8, inner_radius=0.01,
                                holes=(gravpy.Hole(0.01, 0.05, 30.0),)),),
    )
    text = setup_template(mine)
    assert gravpy.Setup.from_toml(text) == mine
    assert "# bending_stiffness = " in text and "[[bodies.holes]]" in text


def test_setup_command_json_and_errors(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["setup", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["setup"] == gravpy.paper_setup().to_dict()
    assert doc["properties"]["resonance_frequency_hz"] == pytest.approx(42.650759)
    assert main(["setup", "--dump", "--out", "x.csv"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("gravpy: error: --out x.csv") and err.count("\n") == 1


def read_csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    lines = path.read_text(encoding="utf-8").splitlines()
    return ([ln for ln in lines if ln.startswith("#")],
            list(csv.DictReader(ln for ln in lines if not ln.startswith("#"))))


@pytest.mark.parametrize("argv, rows", [
    (["force", "--d0", "0.3", "--d0", "0.35", "--harmonic", "2", "--config", "CW-CCW"], 2),
    (["spectrum", "--max-harmonic", "4"], 5),
    (["table2", "--d0-count", "4", "--method", "loglog"], 16),
    (["budget"], None),
])
def test_every_command_keeps_its_results(argv: list[str], rows: int | None, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    csv_path, json_path = tmp_path / "r.csv", tmp_path / "r.json"
    assert main([*argv, "--out", str(csv_path)]) == 0
    printed = capsys.readouterr().out
    assert printed  # the human-readable output is still printed
    assert main([*argv, "--out", str(json_path), "--json"]) == 0
    stdout_doc = json.loads(capsys.readouterr().out)
    doc = json.loads(json_path.read_text(encoding="utf-8"))
    assert doc["meta"]["gravpy_version"] == gravpy.__version__
    assert doc["meta"]["setup"] == gravpy.paper_setup().to_dict()
    assert doc["meta"]["command"].startswith("gravpy " + argv[0])
    assert {k: v for k, v in doc.items() if k != "meta"} == json.loads(
        json.dumps({k: v for k, v in stdout_doc.items() if k != "meta"}))
    comments, table = read_csv(csv_path)
    assert comments[0] == f"# gravpy {gravpy.__version__}"
    assert comments[1].startswith("# command: gravpy " + argv[0])
    setup = json.loads(next(c for c in comments if c.startswith("# setup: "))[len("# setup: "):])
    assert gravpy.Setup.from_dict(setup) == gravpy.paper_setup()
    assert any(c.startswith("# resolution: ") for c in comments)
    if rows is not None:
        assert len(table) == rows
    else:
        assert table


def test_results_csv_of_a_custom_setup_records_it(tmp_path: Path) -> None:
    setup = gravpy.paper_setup().replace(gravitational_constant=6.7e-11)
    path = tmp_path / "s.toml"
    path.write_text(setup.to_toml(), encoding="utf-8")
    out = tmp_path / "f.csv"
    assert main(["force", "--setup", str(path), "--d0", "0.3", "--harmonic", "2",
                 "--config", "CCW-CW", "--out", str(out)]) == 0
    comments, table = read_csv(out)
    recorded = json.loads(next(c for c in comments if c.startswith("# setup: "))[9:])
    assert gravpy.Setup.from_dict(recorded) == setup
    r = gravpy.sweep(setup, [0.3], configs=["CCW-CW"], harmonics=[2])
    assert float(table[0]["gamma_abs"]) == abs(r.gamma[0, 0, 0])


def test_out_is_checked_before_computing(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["table2", "--out", "/no/such/dir/x.csv"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["force", "--d0", "0.3", "--out", "x.png"]) == 2
    assert "must end in .json, .csv or .nc" in capsys.readouterr().err  # force's result is labelled
    assert main(["spectrum", "--out", "x.png"]) == 2
    assert "must end in .json or .csv" in capsys.readouterr().err


def test_readme_keeps_its_promises() -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "pip install . && gravpy table2" in text
    assert "bash scripts/test.sh" in text
    for name in plots.FIGURES:
        assert f"gravpy plot {name}" in text
    assert "gravpy setup --dump" in text and "docs/guide.md" in text
    test_sh = (ROOT / "scripts" / "test.sh").read_text(encoding="utf-8")
    for step in ("cargo doc --no-deps", "docs/tutorial.py", "gen_docs.py --check", "mypy.stubtest"):
        assert step in test_sh


def test_readme_python_example_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    import re

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    code = re.search(r"```python\n(.*?)```", text, re.S)
    assert code is not None
    monkeypatch.chdir(tmp_path)
    exec(compile(code.group(1), "README.md", "exec"), {})
    velocity, power = map(float, capsys.readouterr().out.split())
    assert velocity == pytest.approx(88e-9, rel=0.01) and power == pytest.approx(3.75e-18, rel=0.01)
    assert (tmp_path / "distance.png").read_bytes().startswith(b"\x89PNG")


def test_docs_figures_are_committed_images() -> None:
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import make_figures
    finally:
        sys.path.pop(0)
    for name in make_figures.DOC_FIGURES:
        data = (ROOT / "docs" / "figures" / f"{name}.png").read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 20_000
    guide = (ROOT / "docs" / "guide.md").read_text(encoding="utf-8")
    for name in ("spectrum", "distance", "phasors"):
        assert f"figures/{name}.png" in guide


PUBLIC_MODULES = ("gravpy._engine.setups", "gravpy.analysis.fits", "gravpy.analysis.paper",
                  "gravpy._engine.convergence", "gravpy._engine.fields", "gravpy._engine.sweep",
                  "gravpy.plots", "gravpy._engine.schema", "gravpy.io")


def test_public_functions_have_numpy_docstrings() -> None:
    """Every public callable is documented; in these modules, in numpy style."""
    import importlib

    missing = [n for n in gravpy.__all__ if callable(getattr(gravpy, n))
               and not inspect.getdoc(getattr(gravpy, n))]
    assert not missing
    bad = []
    for mod_name in PUBLIC_MODULES:
        mod = importlib.import_module(mod_name)
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            if not inspect.isfunction(obj):
                continue
            doc = inspect.getdoc(obj) or ""
            params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
            if not doc or (params and "Parameters\n----------" not in doc):
                bad.append(f"{mod_name}.{name}")
            elif "Returns\n-------" not in doc and inspect.signature(obj).return_annotation not in (
                    "None", None):
                bad.append(f"{mod_name}.{name} (no Returns)")
    assert not bad, bad


@pytest.mark.parametrize("module", ["gravpy.plots", "gravpy.io.setup_file"])
def test_docstring_examples_run(module: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0


# --- the site (issue 23, item 11) ---------------------------------------------------------------

#: ``pip install gravpy`` or ``pip install "gravpy[extra]"``: from the package index, where
#: ``gravpy`` is an unrelated project, this fetches a stranger's code.
_FROM_THE_INDEX = re.compile(r"pip\s+install\s+[\"']?gravpy\b")


def _reader_texts() -> dict[str, str]:
    """What a reader or a user's terminal sees: the README, the site's pages and every file of
    the package (docstrings and messages)."""
    files = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
             *sorted((ROOT / "python" / "gravpy").rglob("*.py"))]
    return {str(f.relative_to(ROOT)): f.read_text(encoding="utf-8") for f in files}


def test_no_text_tells_readers_to_install_gravpy_from_the_package_index() -> None:
    bad = {name: m.group(0) for name, text in _reader_texts().items()
           if (m := _FROM_THE_INDEX.search(text)) is not None}
    assert bad == {}


def test_the_site_says_how_to_install_and_why_not_by_name() -> None:
    text = (ROOT / "docs" / "index.md").read_text(encoding="utf-8")
    install = text.split("## Install", 1)[1].split("\n## ", 1)[0]
    assert "unrelated project" in install
    assert "pip install ." in install and ".whl" in install


def test_missing_extra_hints_name_packages_or_a_checkout() -> None:
    from gravpy._optional import EXTRAS, INSTALL, install_hint

    assert set(INSTALL) == set(EXTRAS)
    for extra, modules in EXTRAS.items():
        hint = install_hint(extra)
        assert not _FROM_THE_INDEX.search(hint), hint
        assert f'pip install ".[{extra}]"' in hint and modules[0].split(".")[0] in INSTALL[extra], hint


def _site_hooks() -> Any:
    import importlib.util

    spec = importlib.util.spec_from_file_location("gravpy_sphinx", ROOT / "docs" / "gravpy_sphinx.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_api_summaries_are_the_whole_numpydoc_summary() -> None:
    """autosummary's own rule stopped at the first ". ": "The paper's setup: Table S1 and Sec."."""
    hooks = _site_hooks()
    doc = inspect.getdoc(gravpy.paper_setup)
    assert doc is not None
    first = " ".join(line.strip() for line in doc.split("\n\n", 1)[0].splitlines())
    assert "Sec. 3" in first
    assert hooks.summary(["", *doc.splitlines()]) == first
    assert hooks.summary(["Draw it.", "Also this::", "", "    code"]) == "Draw it. Also this."
    for name in gravpy.__all__:
        text = inspect.getdoc(getattr(gravpy, name))
        if text and callable(getattr(gravpy, name)):
            assert "\n" not in hooks.summary(text.splitlines()), name


def test_docstring_citations_of_the_site_become_links() -> None:
    hooks = _site_hooks()
    pages = hooks.site_pages()
    assert {"design", "guide", "setup-file"} <= pages
    role = hooks.ROLE
    assert hooks.link_pages("the frame (docs/design.md#conventions).", pages) == \
        f"the frame (:{role}:`docs/design.md#conventions`)."
    assert hooks.link_pages("see ``docs/guide.md`` and x", pages) == f"see :{role}:`docs/guide.md` and x"
    for kept in ("``f(docs/design.md)``", "python/docs/design.md", "docs/design.md.bak",
                 ">>> open('docs/design.md')", "README.md", "docs/nowhere.md#x"):
        assert hooks.link_pages(kept, pages) == kept, kept
    # Every citation with an anchor that the package's docstrings make names a heading.
    for name, text in _reader_texts().items():
        for m in re.finditer(r"docs/([\w-]+)\.md#([\w-]+)", text):
            if m.group(1) in pages:
                assert m.group(2) in hooks.anchors(ROOT / "docs" / f"{m.group(1)}.md"), (name, m.group(0))
