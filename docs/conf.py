"""Sphinx configuration of the gravpy documentation site.

    pip install ".[docs]"
    sphinx-build -W -b html docs DIR

Two pages are generated here at build time, into ``docs/_generated/`` (not committed), so that
they cannot drift from the code: the API reference lists every name in ``gravpy.__all__`` (and
the figure functions of ``gravpy.plots``), and the gallery draws every paper figure with the
installed gravpy (again only when the installed package changed), at a low resolution to keep
the build short.
"""

from __future__ import annotations

import hashlib
import inspect
import os
import sys
import time
from pathlib import Path
from typing import Any

import gravpy

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS))
import gravpy_sphinx  # noqa: E402  (beside this file)

GENERATED = DOCS / "_generated"

project = "gravpy"
author = "gravpy developers"
copyright = "2026, gravpy developers"
release = gravpy.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "figures/README*"]
templates_path: list[str] = []
html_theme = "alabaster"
html_title = f"gravpy {release}"
html_static_path: list[str] = []

# Markdown: GitHub-style heading anchors, so `design.md#conventions` works here as on GitHub.
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]
# The guide's links to the tutorial script and README-relative files are downloads, not pages.
suppress_warnings = ["myst.header"]

autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"  # numpydoc shows the documented types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()
numpydoc_xref_param_type = False

nitpicky = False


def setup(app: Any) -> None:
    """Register the site's hooks (docs/gravpy_sphinx.py): the docstring hook (numpydoc runs
    first, then this), the ``gravpy-page`` role it writes, and the API table's summaries."""
    from sphinx.ext import autosummary

    app.connect("autodoc-process-docstring", gravpy_sphinx.process_docstring, priority=600)
    app.connect("builder-inited", gravpy_sphinx.remember_builder)
    app.add_role(gravpy_sphinx.ROLE, gravpy_sphinx.page_role)
    # autosummary has no option for its summary rule; it calls this module-level function.
    autosummary.extract_summary = gravpy_sphinx.summary


def _public(module: object) -> list[str]:
    return list(getattr(module, "__all__"))


def write_api_page() -> None:
    """The API page: one autosummary entry per name in ``gravpy.__all__``."""
    callables, data = [], []
    for name in _public(gravpy):
        obj = getattr(gravpy, name)
        if name.startswith("__"):
            continue
        (callables if inspect.isclass(obj) or callable(obj) else data).append(name)
    from gravpy import plots

    figure_names = [n for n in _public(plots) if callable(getattr(plots, n))]
    lines = [
        "API reference",
        "=============",
        "",
        "Generated from the docstrings at build time: every name in ``gravpy.__all__``, then",
        "the figure functions of :mod:`gravpy.plots`. All quantities are SI; see",
        ":doc:`../design` for the conventions.",
        "",
        f"``gravpy.__version__`` is ``{gravpy.__version__}``.",
        "",
        ".. currentmodule:: gravpy",
        "",
        "Functions and classes",
        "---------------------",
        "",
        ".. autosummary::",
        "   :toctree: api",
        "",
        *[f"   {n}" for n in callables],
        "",
        "Constants",
        "---------",
        "",
    ]
    for name in data:
        value = getattr(gravpy, name)
        text = repr(value)
        if len(text) > 70:
            text = f"{type(value).__name__} of {len(value)} entries" if hasattr(value, "__len__") else text[:70]
        lines += [f".. data:: {name}", "", f"   ``{text}``", ""]
    lines += [
        "Figures (gravpy.plots)",
        "----------------------",
        "",
        ".. currentmodule:: gravpy.plots",
        "",
        ".. autosummary::",
        "   :toctree: api",
        "",
        *[f"   {n}" for n in figure_names],
        "",
    ]
    _write_if_changed(GENERATED / "api.rst", "\n".join(lines))


def _write_if_changed(path: Path, text: str) -> None:
    """Unchanged pages keep their time stamp, so Sphinx does not read them again."""
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def _installed_gravpy_hash() -> str:
    """A hash of the installed package's files: the same code draws the same figures."""
    digest = hashlib.sha256()
    for path in sorted(Path(gravpy.__file__).parent.rglob("*")):
        if path.is_file() and path.suffix != ".pyc":
            digest.update(path.name.encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def write_gallery() -> None:
    """The gallery page and its images: every paper figure, drawn now."""
    from gravpy import plots

    images = GENERATED / "gallery"
    images.mkdir(parents=True, exist_ok=True)
    dpi = int(os.environ.get("GRAVPY_DOCS_DPI", "80"))
    lines = [
        "# Gallery",
        "",
        "Every figure of the paper's theory, and a calibrator's test-mass force, drawn by the",
        "installed gravpy while this site was built (the paper's setup, or the LIGO calibrator's,",
        "at the default resolution). Each comes from one command,",
        "`gravpy plot NAME`, and one Python function returning a matplotlib `Figure`.",
        "",
    ]
    # Drawing takes most of the build: figures are redrawn only when the installed gravpy,
    # matplotlib or the dpi changed (GRAVPY_DOCS_GALLERY=0 never redraws an existing image;
    # =1 always redraws).
    import matplotlib

    key = f"{_installed_gravpy_hash()} matplotlib={matplotlib.__version__} dpi={dpi}"
    key_file = images / "drawn-by.txt"
    mode = os.environ.get("GRAVPY_DOCS_GALLERY", "auto")
    draw = mode == "1" or (mode != "0" and (not key_file.exists() or key_file.read_text() != key))
    # The paper's figures draw its setup by default; a test mass's figure draws the LIGO
    # calibrator shipped in examples/setups.
    ligo = Path(__file__).resolve().parent.parent / "examples" / "setups" / "ligo-ncal.toml"
    arguments: dict[str, tuple[dict[str, object], str]] = {
        "test-mass-force": ({"setup": gravpy.load_setup(ligo), "d0": 0.933045713903854},
                            " --setup examples/setups/ligo-ncal.toml --d0 0.933045713903854"),
        "yukawa": ({"ranges": [0.01, 0.0316, 0.1, 0.316, 1.0, 3.16, 10.0]}, " --ranges 0.01 10 7"),
    }
    for name, (_, figure) in plots.FIGURES.items():
        start = time.perf_counter()
        path = images / f"{name}.png"
        kwargs, cli = arguments.get(name, ({}, ""))
        if draw or not path.exists():
            path = plots.save_figure(figure(**kwargs), path, dpi=dpi)
        seconds = time.perf_counter() - start
        doc = (inspect.getdoc(figure) or "").split("\n\n", 1)[0].replace("\n", " ")
        lines += [
            f"## {name}",
            "",
            doc,
            "",
            f"`gravpy plot {name}{cli}` · `gravpy.plots.{figure.__name__}()`",
            "",
            f"![{name}](gallery/{path.name})",
            "",
        ]
        if draw:
            print(f"gallery: drew {name} in {seconds:.1f} s", file=sys.stderr)
    if draw:
        key_file.write_text(key)
    _write_if_changed(GENERATED / "gallery.md", "\n".join(lines))


GENERATED.mkdir(exist_ok=True)
write_api_page()
write_gallery()
