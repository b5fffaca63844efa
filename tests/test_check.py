"""``tacnav check``: file:line errors and exit codes, as a user sees them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from reasoner.cli import main

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "strategies"


def check(capsys, *argv):
    code = main(["check", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def test_good_file_exits_0_and_lists_entries(capsys):
    code, out, err = check(capsys, DATA / "good.pl")
    assert code == 0
    assert err == ""
    assert f"{DATA / 'good.pl'}: ok, entry points:" in out
    assert "  navigate_to/1  Plan the shortest path and follow it once." in out
    assert "  plan_only/2  Plan the shortest path from where the robot is." in out


def test_syntax_error_prints_file_line_and_exits_1(capsys):
    code, out, err = check(capsys, DATA / "syntax_error.pl")
    assert code == 1
    assert f"{DATA / 'syntax_error.pl'}:6: error: Syntax error: Operator expected" in err.splitlines()
    assert out == ""


def test_undefined_predicate_prints_file_line_and_exits_1(capsys):
    code, _, err = check(capsys, DATA / "undefined.pl")
    assert code == 1
    assert f"{DATA / 'undefined.pl'}:7: error: call to undefined procedure plan_route/3" in err.splitlines()


def test_every_file_is_checked(capsys):
    code, out, err = check(capsys, DATA / "undefined.pl", DATA / "good.pl", DATA / "syntax_error.pl")
    assert code == 1
    assert "undefined.pl:7:" in err and "syntax_error.pl:6:" in err
    assert "good.pl: ok" in out


def test_missing_file_exits_2(capsys):
    code, out, err = check(capsys, DATA / "no_such_strategy.pl")
    assert code == 2
    assert err.strip() == f"tacnav check: no such strategy file: {DATA / 'no_such_strategy.pl'}"


def test_bare_name_means_a_shipped_strategy(capsys):
    shipped = sorted((ROOT / "strategies").glob("*.pl"))
    assert shipped, "no shipped strategy"
    code, out, err = check(capsys, shipped[0].name)
    assert str(ROOT / "strategies" / shipped[0].name) in out + err
    assert code in (0, 1)


def test_sandbox_refusal_exits_1(capsys):
    code, _, err = check(capsys, "--sandbox", DATA / "sb_shell_body.pl")
    assert code == 1
    assert "sb_shell_body.pl:3: error: sandbox refuses entry point navigate_to/1: it can call shell(" in err


def test_sandbox_good_file_exits_0(capsys):
    code, out, _ = check(capsys, "--sandbox", DATA / "good.pl")
    assert code == 0
    assert "ok (sandboxed)" in out


@pytest.mark.parametrize("sandbox", [False, True], ids=["trusted", "sandboxed"])
def test_a_file_declaring_module_user_gets_one_line_and_exit_1(capsys, sandbox):
    code, out, err = check(capsys, *(["--sandbox"] if sandbox else []), DATA / "sb_module_user.pl")
    assert code == 1
    assert out == ""
    expected = ("sandbox refuses the module declaration: module user exists; "
                "a sandboxed strategy is loaded into a fresh module of its own" if sandbox
                else "a strategy file cannot declare module user: "
                     "a module-less file is loaded into user (remove the module/2 declaration)")
    assert err.splitlines() == [f"{DATA / 'sb_module_user.pl'}:1: error: {expected}",
                                f"{DATA / 'sb_module_user.pl'}: 1 error"]


@pytest.mark.parametrize("name", ["sb_module_tacnav.pl", "sb_module_prolog.pl"])
def test_sandbox_refuses_a_module_declaration_naming_a_trusted_module(capsys, name):
    code, out, err = check(capsys, "--sandbox", DATA / name)
    assert code == 1
    assert "ok" not in out
    module = name[len("sb_module_"):-3]
    assert f"{DATA / name}:1: error: sandbox refuses the module declaration: module {module} exists" in err
    assert "abolished" not in err           # module prolog was not redefined


def test_the_installed_command(tmp_path):
    """The `tacnav` console script, in a fresh process, from another directory."""
    exe = Path(sys.executable).parent / "tacnav"
    res = subprocess.run([str(exe), "check", str(DATA / "undefined.pl")], capture_output=True, text=True,
                         cwd=tmp_path, timeout=120)
    assert res.returncode == 1
    assert "undefined.pl:7: error: call to undefined procedure plan_route/3" in res.stderr
    assert "Traceback" not in res.stderr


SHIPPED = sorted((ROOT / "strategies").glob("*.pl"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_strategy_is_valid_and_sandbox_safe(path):
    from reasoner.bridge.engine import Engine
    from reasoner.run.strategy import vet_strategy

    info, problems = vet_strategy(Engine.instance(), path, sandbox=True, exclusive=True)
    assert [str(p) for p in problems if p.kind == "error"] == []
    assert info.entries, f"{path.name} declares no entry point"
