"""Optional dependencies: import them, or fail in one line that names the extra to install.

gravpy's core needs numpy, scipy and tqdm. Figures need matplotlib (the ``plot`` extra), dask
schedulers need dask.distributed (the ``distributed`` extra), and labelled results need xarray
(``to_xarray()`` and NetCDF files, the ``xarray`` extra) or pandas (``to_dataframe()``, the
``pandas`` extra). Code that uses one of them
calls :func:`require` (to import it) or :func:`check` (to fail before any work starts, without
paying for the import), and a missing package becomes a :class:`MissingDependencyError`, an
:class:`ImportError` whose message is the install hint, e.g.
``figures need matplotlib: pip install matplotlib (in a gravpy checkout: pip install ".[plot]")``.
The command line prints it as ``gravpy: error: ...`` and exits with status 2.

The hint names the packages themselves, not ``pip install plot`` (``pip install ".[plot]"`` in a checkout): on the package
index, ``gravpy`` is an unrelated project, which that command would fetch wherever this
gravpy is not the one installed (see "Install" in docs/index.md).
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType
from typing import Optional

__all__ = ["EXTRAS", "INSTALL", "MissingDependencyError", "check", "install_hint", "require"]

#: The extras of the ``gravpy`` distribution and the top-level modules each one provides
#: (the tests check this against ``pyproject.toml``).
EXTRAS: dict[str, tuple[str, ...]] = {
    "plot": ("matplotlib",),
    "distributed": ("dask", "distributed"),
    "xarray": ("xarray", "pandas"),
    "pandas": ("pandas",),
}


#: What ``pip install`` takes to bring each extra's packages without naming ``gravpy``.
INSTALL: dict[str, str] = {
    "plot": "matplotlib",
    "distributed": '"dask[distributed]"',
    "xarray": "xarray",
    "pandas": "pandas",
}


def install_hint(extra: str) -> str:
    """The command that installs an extra's packages, and the one for a gravpy checkout."""
    return f'pip install {INSTALL[extra]} (in a gravpy checkout: pip install ".[{extra}]")'


class MissingDependencyError(ImportError):
    """An optional dependency is not installed; the message says which extra brings it.

    Attributes
    ----------
    extra : str
        The extra of gravpy that installs it (``pip install ".[extra]"`` in a checkout).
    """

    def __init__(self, module: str, *, extra: str, what: str, package: Optional[str] = None,
                 verb: str = "need") -> None:
        self.extra = extra
        super().__init__(
            f"{what} {verb} {package or module}: {install_hint(extra)}", name=module
        )


def _known(module: str, extra: str) -> None:
    top = module.split(".")[0]
    if top not in EXTRAS.get(extra, ()):
        raise ValueError(f"module {module!r} is not provided by a gravpy extra {extra!r}")


def check(module: str, *, extra: str, what: str, package: Optional[str] = None,
          verb: str = "need") -> None:
    """Fail now if ``module`` cannot be found, without importing it.

    Parameters
    ----------
    module : str
        The module to look for, e.g. ``"matplotlib"``.
    extra : str
        The gravpy extra that installs it, e.g. ``"plot"``.
    what : str
        What needs it, as the plural subject of the message, e.g. ``"figures"``.
    package : str, optional
        The package name to show, when it differs from ``module`` (e.g. ``"dask.distributed"``).
    verb : str
        ``"need"`` after a plural ``what``, ``"needs"`` after a singular one (``"NetCDF
        output"``).

    Raises
    ------
    MissingDependencyError
        If the module is not installed.
    """
    _known(module, extra)
    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a parent package is missing or half-imported
        found = False
    if not found:
        raise MissingDependencyError(module, extra=extra, what=what, package=package, verb=verb)


def require(module: str, *, extra: str, what: str, package: Optional[str] = None,
            verb: str = "need") -> ModuleType:
    """Import ``module``, or raise an ImportError that names the extra to install.

    Parameters
    ----------
    module : str
        The module to import, e.g. ``"matplotlib"``.
    extra : str
        The gravpy extra that installs it, e.g. ``"plot"``.
    what : str
        What needs it, as the plural subject of the message, e.g. ``"figures"``.
    package : str, optional
        The package name to show, when it differs from ``module``.
    verb : str
        ``"need"`` or ``"needs"``, as :func:`check`.

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingDependencyError
        If the module (or one it needs) cannot be imported; the original ImportError is its
        ``__cause__``.

    Examples
    --------
    >>> require("json", extra="plot", what="figures")
    Traceback (most recent call last):
        ...
    ValueError: module 'json' is not provided by a gravpy extra 'plot'
    """
    _known(module, extra)
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise MissingDependencyError(module, extra=extra, what=what, package=package, verb=verb) from e
