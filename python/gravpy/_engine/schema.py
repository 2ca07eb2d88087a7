"""The setup-file schema as tables: every key, its unit, its meaning and its allowed range.

The one source is gravkernel: its spec structs (``crates/gravkernel/src/setup/spec.rs``) define
and validate the setup file, and the JSON schema generated from them (``setup_json_schema``,
with schemars) carries their doc comments as descriptions, the unit of every key (``x-unit``)
and the ranges validation checks. The package ships that schema as
``python/gravpy/setup_schema.json``, which ``tests/setup_schema_file.rs`` keeps byte for byte
equal to gravkernel's output (so the extension carries no schema generator: 64 kB of the
compressed wheel). This module reads it into :data:`TABLES`, one :class:`Table` per table of a
file (the ``[[bodies]]`` table split by its ``kind``), with the keys in the order of the
dataclasses of :mod:`gravpy._engine.setups`, which mirror the spec one to one and give the
optional keys their defaults. Generated from it, so none of them can drift from the code:

- ``gravpy setup --dump``: a commented TOML template (:func:`gravpy.io.setup_template`);
- ``docs/setup-file.md``: the setup-file reference (``scripts/gen_docs.py``);
- the tests, which check that the tables name exactly the dataclasses' fields and that the
  template parses back to the setup it was written from.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from .setups import Bar, Cylinder, Detector, Hole, PointBody, Rotor, Sector, Setup, Yukawa

__all__ = ["Field", "Table", "TABLES", "SCHEMA", "table", "table_fields"]

# Read beside the package's modules: a package with an extension module is never imported from
# a zip, and importlib.resources would import some 30 modules more.

#: The setup file's JSON schema (draft 2020-12), as gravkernel generates it.
SCHEMA: dict[str, Any] = json.loads(
    (Path(__file__).resolve().parent.parent / "setup_schema.json").read_text(encoding="utf-8"))


@dataclass(frozen=True)
class Field:
    """One key of a setup-file table.

    Parameters
    ----------
    name : str
        The TOML key (and the dataclass field of the same name).
    unit : str
        SI unit, ``"-"`` when dimensionless.
    description : str
        What it is, in one line.
    required : bool
        Whether the key must be present. Optional keys take the dataclass default, which
        :func:`table_fields` reports.
    allowed : str
        The values validation accepts, e.g. ``"> 0"``, ``">= 0"``, ``"> -45, < 45"``,
        ``"any"`` (any finite number), ``"each > 0"`` (a list), ``'"cylinder" or "points"'``;
        ``""`` for a key holding tables.
    """

    name: str
    unit: str
    description: str
    required: bool = False
    allowed: str = ""


@dataclass(frozen=True)
class Table:
    """One table of the setup file.

    Parameters
    ----------
    header : str
        How it appears in a file: ``""`` (top level), ``"[detector]"``, ``"[[bars]]"``, ...
    cls : type, optional
        The dataclass it maps to (``None`` for the top level, which is :class:`Setup`).
    summary : str
        One paragraph on what the table describes.
    fields : tuple of Field
    """

    header: str
    cls: Optional[type]
    summary: str
    fields: tuple[Field, ...]


def _allowed(prop: dict[str, Any]) -> str:
    """The values a schema property allows, in words: its range (``"any"`` for an unbounded
    number), its items' range for a list of numbers, its choices; ``""`` for a table."""
    if "enum" in prop:
        return " or ".join(f'"{v}"' for v in prop["enum"])
    if prop.get("type") == "array":
        inner = _allowed(prop.get("items", {}))
        return f"each {inner}" if inner not in ("", "any") else inner
    types = prop.get("type", ())
    if "number" not in types and "integer" not in types:
        return ""
    bounds = [f"{op} {prop[key]:g}" for key, op in (
        ("minimum", ">="), ("exclusiveMinimum", ">"), ("exclusiveMaximum", "<"), ("maximum", "<="))
        if key in prop]
    return ", ".join(bounds) or "any"


def _definition(ref: str) -> dict[str, Any]:
    definition: dict[str, Any] = SCHEMA["$defs"][ref.rpartition("/")[2]]
    return definition


def _ref(prop: dict[str, Any]) -> Optional[str]:
    """The definition a table's key refers to: directly, as its items, or as the table of an
    optional one (``anyOf`` the table and null); ``None`` for a plain key."""
    for candidate in (prop, prop.get("items", {}), *prop.get("anyOf", ())):
        if "$ref" in candidate:
            ref: str = candidate["$ref"]
            return ref
    return None


def _is_table(prop: dict[str, Any]) -> bool:
    return _ref(prop) is not None


def _build(
    definition: dict[str, Any], cls: Optional[type], kind: Optional[str] = None,
    default_kind: Optional[str] = None,
) -> Table:
    """The table of one schema definition, keys in the dataclass's order; for ``[[bodies]]``
    and ``[detector]`` the keys of one ``kind`` (``kind`` first). ``default_kind`` is the
    kind a table without a ``kind`` key has (a ``[detector]`` is a beam): its header and
    keys are the plain table's, its required keys that kind's."""
    properties: dict[str, Any] = definition["properties"]
    required = set(definition.get("required", ()))
    header = definition["x-table"]
    summary = definition["description"]
    names = [f.name for f in dataclasses.fields(cls if cls is not None else Setup)]
    if kind is not None:
        header = f'{header} kind = "{kind}"'
        summary = definition["x-kind-summaries"][kind]
        names = ["kind", *names]
    elif default_kind is not None:
        summary = definition["x-kind-summaries"][default_kind]
    else:
        # The top level documents its own keys; the tables have theirs.
        names = [n for n in names if not (cls is None and _is_table(properties[n]))]
    fields = []
    for name in names:
        prop = properties[name]
        own = kind if kind is not None else default_kind
        needed = name in required or (own is not None and own in prop.get("x-required-for", ()))
        allowed = f'"{kind}"' if name == "kind" else _allowed(prop)
        fields.append(Field(name, prop["x-unit"], prop["description"], needed, allowed))
    return Table(header, cls, summary, tuple(fields))


def _tables() -> tuple[Table, ...]:
    detector = _definition(SCHEMA["properties"]["detector"]["$ref"])
    bar = _definition(SCHEMA["properties"]["bars"]["items"]["$ref"])
    body = _definition(SCHEMA["properties"]["bodies"]["items"]["$ref"])
    hole = _definition(body["properties"]["holes"]["items"]["$ref"])
    yukawa_ref = _ref(SCHEMA["properties"]["yukawa"])
    assert yukawa_ref is not None
    yukawa = _definition(yukawa_ref)
    from .test_masses import TestMass

    # The first seven in their historical order (callers index them); the test mass and the
    # calibrators' rotors after.
    return (
        _build(SCHEMA, None),
        _build(detector, Detector, default_kind="beam"),
        _build(bar, Bar),
        _build(body, Cylinder, "cylinder"),
        _build(hole, Hole),
        _build(body, PointBody, "points"),
        _build(yukawa, Yukawa),
        _build(detector, TestMass, "test-mass"),
        _build(body, Sector, "sector"),
        _build(body, Rotor, "parts"),
    )


#: The tables of a setup file: a beam's in the order of a file (the holes after their
#: cylinder), then a test mass's ``[detector]``, the sector and the rotor of parts.
TABLES: tuple[Table, ...] = _tables()


def table_fields(table: Table) -> list[tuple[Field, Any]]:
    """Each field of ``table`` with its default (``dataclasses.MISSING`` when required).

    Parameters
    ----------
    table : Table

    Returns
    -------
    list of (Field, default)
        The top level's defaults come from :class:`gravpy.Setup`.
    """
    cls = table.cls if table.cls is not None else Setup
    defaults: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        if f.default is not dataclasses.MISSING:
            defaults[f.name] = f.default
        elif f.default_factory is not dataclasses.MISSING:
            defaults[f.name] = f.default_factory()
    return [(f, defaults.get(f.name, dataclasses.MISSING)) for f in table.fields]


def table(header: str) -> Table:
    """The table of ``TABLES`` with this header (``""`` for the top level).

    Parameters
    ----------
    header : str
        E.g. ``"[detector]"`` or ``'[[bodies]] kind = "cylinder"'``.

    Returns
    -------
    Table
    """
    return next(t for t in TABLES if t.header == header)
