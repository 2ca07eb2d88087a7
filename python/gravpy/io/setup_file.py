"""Setup files: reading a TOML setup (:func:`load_setup`) and writing one as a commented
template (:func:`setup_template`, ``gravpy setup --dump``) from the schema table of
:mod:`gravpy._engine.schema`, every key with its unit and meaning.
"""

from __future__ import annotations

import dataclasses
import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Sequence, Union

from .. import _gravpy
from .._engine.arguments import checked
from .._engine.schema import Field, Table, table, table_fields
from .._engine.setups import Bar, Cylinder, Setup, paper_setup

if TYPE_CHECKING:
    from .._engine.test_masses import TestMassSetup
from .._gravpy import __version__
from .files import read_text
from ..errors import OutOfRangeError, SetupFileError, with_context

__all__ = ["load_setup", "setup_template"]


@checked
def load_setup(path: Union[str, Path]) -> Union[Setup, "TestMassSetup"]:
    """Read a TOML setup file (format: ``docs/setup-file.md``; a template:
    ``gravpy setup --dump``): a beam's :class:`~gravpy.Setup`, or with ``[detector] kind =
    "test-mass"`` a :class:`~gravpy.TestMassSetup`.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    Setup or TestMassSetup
        The validated setup. A bad file raises ``ValueError`` naming the file, the key and,
        for syntax errors and unknown keys, the line.
    """
    p = Path(path)
    text = read_text(p, "setup file")
    try:
        data = _gravpy.parse_setup(text)
        if data.get("detector", {}).get("kind") == "test-mass":
            from .._engine.test_masses import TestMassSetup

            return TestMassSetup.from_dict(data)
        return Setup.from_dict(data)
    except ValueError as e:
        raise with_context(e, str(p), SetupFileError) from None


def _wrap(text: str) -> list[str]:
    """A paragraph as TOML comment lines."""
    return ["# " + line for line in textwrap.wrap(text.replace("`", ""), 88)]


def _value(v: Any) -> str:
    """A TOML literal (floats always with a point or exponent, so they stay floats)."""
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    x = float(v)
    if not math.isfinite(x):
        raise OutOfRangeError(f"{v!r} cannot be written to a setup file: it must be finite")
    return repr(x)


def _body_lines(body: Any, prefix: str = "bodies") -> list[str]:
    """The lines of a points, sector or parts body (a part's tables are ``[[bodies.parts]]``)."""
    d = body.to_dict()
    if d["kind"] == "parts":
        out = _lines(table('[[bodies]] kind = "parts"'), d, skip=("parts",))
        for part in body.parts:
            out += [f"[[{prefix}.parts]]"]
            if isinstance(part, Cylinder):
                values = {k: v for k, v in part.to_dict().items() if k != "holes"}
                out += _lines(table('[[bodies]] kind = "cylinder"'), values, skip=("holes",))
                for hole in part.holes:
                    out += [f"[[{prefix}.parts.holes]]"]
                    out += _lines(table("[[bodies.holes]]"), dataclasses.asdict(hole))
            else:
                out += _body_lines(part, f"{prefix}.parts")
        return out
    return _lines(table(f'[[bodies]] kind = "{d["kind"]}"'), d)


def _comment(f: Field, default: Any) -> str:
    unit = "" if f.unit == "-" else f"{f.unit}; "
    if f.required:
        need = "required"
    elif default is dataclasses.MISSING or default is None or default == ():
        need = "optional"
    else:
        need = f"optional, default {_value(default)}"
    return f"# {unit}{f.description} ({need})"


def _lines(
    table: Table,
    values: dict[str, Any],
    skip: Sequence[str] = (),
    examples: Optional[dict[str, Any]] = None,
) -> list[str]:
    """``key = value   # comment`` for every field; absent optional ones commented out (with
    an equivalent value from ``examples`` where one is known)."""
    rows: list[tuple[str, str]] = []
    for f, default in table_fields(table):
        if f.name in skip:
            continue
        value = values.get(f.name)
        if value is None:
            example = (examples or {}).get(f.name)
            shown = "..." if example is None else f"{float(example):.6e}"
            rows.append((f"# {f.name} = {shown}", _comment(f, default)))
        else:
            rows.append((f"{f.name} = {_value(value)}", _comment(f, default)))
    width = max(len(a) for a, _ in rows)
    return [f"{a:<{width}}  {b}" for a, b in rows]


def setup_template(setup: Optional[Setup] = None, *, title: Optional[str] = None) -> str:
    """A commented TOML setup file: every key with its unit and meaning.

    The file parses back to ``setup`` (:func:`gravpy.load_setup`). Optional keys that the
    setup leaves unset are listed commented out, and a commented example shows a general
    rotor (``[[bodies]]``).

    Parameters
    ----------
    setup : Setup, optional
        The setup to write (default: the paper's, Table S1 and Sec. 3).
    title : str, optional
        First comment line (default: names the paper's setup, or "a gravpy setup").

    Returns
    -------
    str
        The TOML text.

    Examples
    --------
    >>> import gravpy
    >>> from gravpy.io import setup_template
    >>> text = setup_template()
    >>> gravpy.Setup.from_toml(text) == gravpy.paper_setup()
    True
    """
    s = setup if setup is not None else paper_setup()
    if title is None:
        title = ("The paper's setup: Brack et al., Table S1 and Sec. 3 (x0 = 800 mm, Q = 44819, "
                 "f0 = 42.650759 Hz)" if s == paper_setup() else "A gravpy setup")
    d = s.to_dict()
    out = [
        f"# {title}.",
        f"# Written by `gravpy setup --dump` (gravpy {__version__}). TOML, SI units, angles in",
        "# degrees; unknown keys are errors. Use it with `gravpy COMMAND --setup FILE` or",
        "# gravpy.load_setup(FILE); every key is described in docs/setup-file.md.",
        "# Axes: x along the detector beam (0..length), y from the detector towards the",
        "# transmitters, z up. The distance d0 is not part of a setup: commands take it.",
        "",
    ]
    out += _lines(table(""), d)
    out += ["", *_wrap(table("[detector]").summary), "[detector]"]
    det = dict(d["detector"])
    # The stiffness the file does not use, as an equivalent commented-out alternative.
    i_z = det["height"] * det["width"] ** 3 / 12.0
    examples: dict[str, Any] = {}
    if "bending_stiffness" in det and "youngs_modulus" not in det:
        examples["youngs_modulus"] = det["bending_stiffness"] / i_z
    elif "youngs_modulus" in det and "bending_stiffness" not in det:
        examples["bending_stiffness"] = det["youngs_modulus"] * i_z
    out += _lines(table("[detector]"), det, examples=examples)
    bar_table = table("[[bars]]")
    for i, bar in enumerate(d["bars"]):
        out += [""]
        if i == 0:
            out += _wrap(bar_table.summary)
        out += [f"# bar {i + 1}", "[[bars]]"]
        full = {f.name: getattr(s.bars[i], f.name) for f in dataclasses.fields(Bar)}
        out += _lines(bar_table, full)
    for i, body in enumerate(s.bodies):
        out += ["", f"# rotor {len(s.bars) + i + 1}", "[[bodies]]"]
        if isinstance(body, Cylinder):
            values = {k: v for k, v in body.to_dict().items() if k != "holes"}
            out += _lines(table('[[bodies]] kind = "cylinder"'), values, skip=("holes",))
            for hole in body.holes:
                out += ["[[bodies.holes]]"]
                out += _lines(table("[[bodies.holes]]"), dataclasses.asdict(hole))
        else:
            out += _body_lines(body)
    if not s.bodies:
        out += [
            "",
            "# General rotors follow the bars as [[bodies]] tables (see docs/setup-file.md), e.g.",
            "# [[bodies]]",
            '# kind = "cylinder"      # or "points": x_points, y_points, z_points, masses',
            "# radius = 0.1",
            "# height = 0.02",
            "# density = 19250.0",
            "# x = 0.5",
            "# [[bodies.holes]]",
            "# radius = 0.02",
            "# distance = 0.06",
        ]
    yukawa_table = table("[yukawa]")
    if s.yukawa is not None:
        out += ["", *_wrap(yukawa_table.summary), "[yukawa]"]
        out += _lines(yukawa_table, s.yukawa.to_dict())
    else:
        out += [
            "",
            "# A Yukawa term added to Newton's law (default: none, pure Newton), e.g.",
            "# [yukawa]",
            "# alpha = 1.0e-3",
            "# range = 0.05",
        ]
    text = "\n".join(out) + "\n"
    # The template must describe exactly the setup it was written from.
    _gravpy.validate_setup(_gravpy.parse_setup(text))
    return text
