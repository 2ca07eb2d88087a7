"""``gravpy --help`` answers from a stored copy of the parser's help, without importing numpy
or the command modules (issue 15: the CLI starts quickly), and says exactly what the full
parser says."""

from __future__ import annotations

import os
import subprocess
import sys
from typing import Any

import pytest

import gravpy.cli
from gravpy.cli import _top_help
from gravpy.cli.app import main as full_main


def _full_help(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as stop:
        full_main(argv)
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


@pytest.mark.parametrize("argv", [["--help"], ["-h"]])
def test_the_stored_help_is_the_parsers(argv: list[str], capsys: pytest.CaptureFixture[str],
                                        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", str(_top_help.WIDTH + 2))
    status, full_out, _ = _full_help(capsys, argv)
    assert status == 0
    assert gravpy.cli.main(argv) == 0
    quick_out, _ = capsys.readouterr()
    assert quick_out == full_out == _top_help.TEXT


def test_no_command_prints_the_help_as_a_usage_error(capsys: pytest.CaptureFixture[str],
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", str(_top_help.WIDTH + 2))
    assert full_main([]) == 2
    full = capsys.readouterr()
    assert gravpy.cli.main([]) == 2
    quick = capsys.readouterr()
    assert quick.err == full.err == _top_help.TEXT and quick.out == full.out == ""


def test_another_width_uses_the_full_parser(capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "50")
    with pytest.raises(SystemExit):
        gravpy.cli.main(["--help"])
    narrow = capsys.readouterr().out
    assert narrow != _top_help.TEXT and max(len(line) for line in narrow.splitlines()) <= 48


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    assert gravpy.cli.main(["--version"]) == 0
    assert capsys.readouterr().out == f"gravpy {gravpy.__version__}\n"


def test_help_imports_neither_numpy_nor_the_commands() -> None:
    code = ("import sys; from gravpy.cli import main; main(['--help']); "
            "print(sorted(m for m in ('numpy', 'gravpy.cli.app', 'gravpy._engine.sweep') "
            "if m in sys.modules), file=sys.stderr)")
    env = {**os.environ, "COLUMNS": str(_top_help.WIDTH + 2)}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout == _top_help.TEXT
    assert p.stderr.strip() == "[]"


def _registered(parser: object) -> dict[str, object]:
    sub = next(a for a in parser._actions if a.dest == "command")  # type: ignore[attr-defined]
    return dict(sub.choices)


def test_each_command_builds_the_same_parser_alone() -> None:
    """A command's run builds its own module's parsers only (gravpy.cli.app._COMMAND_MODULES):
    the table lists every command the modules register, and a command's parser built alone
    has the same options and defaults as in the whole parser."""
    from gravpy.cli import app

    whole = _registered(app.build_parser())
    listed = [c for commands in app._COMMAND_MODULES.values() for c in commands]
    assert listed == list(whole)  # every command, once, in the order of gravpy --help
    for command in listed:
        alone = _registered(app.build_parser(command))
        assert list(alone) == [c for cs in app._COMMAND_MODULES.values() if command in cs
                               for c in cs]
        assert alone[command].format_help() == whole[command].format_help()  # type: ignore[attr-defined]
        assert _defaults(alone[command]) == _defaults(whole[command])


def _defaults(parser: Any) -> dict[str, Any]:
    """Every option's default, and what ``set_defaults`` gave (the command's run function)."""
    return {**{a.dest: a.default for a in parser._actions}, **parser._defaults}
