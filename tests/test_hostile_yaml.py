"""Hostile YAML in maps, scenarios and families: one line naming the file and key, exit 2, bounded cost.

Each class of attack is tried on the loaders in this process when it is cheap
even on a loader without limits, and through the CLI (``tacnav run``,
``tacnav batch``) in a child process with a time-out and an address-space
limit when a loader without limits would take minutes or gigabytes.
"""

import resource
import subprocess
import sys
from pathlib import Path

import pytest

from planning.errors import MapFormatError
from planning.map import load_map, node_get_geometry
from planning.yamlio import ALIAS_BUDGET, MAX_BYTES, MAX_DEPTH
from reasoner.batch.family import FamilyError, load_family
from reasoner.run.scenario import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parent.parent
IRST = (ROOT / "scenarios/maps/irst.yaml").read_text()
FAMILY = (ROOT / "scenarios/families/irst_disturbed.yaml").read_text().replace("../maps/irst.yaml", "maps/m.yaml")
SCENARIO = "name: t\nmap: maps/m.yaml\nstart: reception\ngoal: printer_ux\nstrategy: reactive.pl\ntime_limit: 100\n"
#: 9 ** 9 "lol"s from about 380 bytes (billion laughs)
BOMB = "[&a [lol,lol,lol,lol,lol,lol,lol,lol,lol], " + ", ".join(
    f"&{b} [{', '.join([f'*{a}'] * 9)}]" for a, b in zip("abcdefgh", "bcdefghi")
) + "]"
DEEP = "[" * 50_000 + "]" * 50_000
FAR_NODE = "  far:          {type: room, x: 0.0, y: -100.0, size: [1.0e+200, 1]}\n"


def _files(tmp_path, *, map_text=IRST, scenario=SCENARIO, family=FAMILY, encoding="utf-8"):
    (tmp_path / "maps").mkdir(exist_ok=True)
    (tmp_path / "maps/m.yaml").write_bytes(map_text.encode(encoding))
    (tmp_path / "t.yaml").write_bytes(scenario.encode(encoding))
    (tmp_path / "fam.yaml").write_bytes(family.encode(encoding))
    return tmp_path


def _with_node(text, node_line):
    return text.replace("nodes:\n", "nodes:\n" + node_line, 1)


def _one_line(exc_info):
    text = str(exc_info.value)
    assert "\n" not in text and len(text) < 400, text
    return text


# -- in this process --------------------------------------------------------------------------

MAP_CASES = {
    "latin-1 bytes": (IRST.replace("# A simplified map", "# A simplified café map"), "latin-1",
                      r"maps/m\.yaml:1: map file is not UTF-8 text: byte 0xe9 at offset 18 \(invalid continuation byte\)"),
    "50,000-deep nesting": (IRST.replace("crowding_expiry: 120", "crowding_expiry: " + DEEP), "utf-8",
                            rf"maps/m\.yaml:7: crowding_expiry\[0\].*: lists and mappings nest deeper than {MAX_DEPTH}"),
    "size 1e200": (_with_node(IRST, FAR_NODE), "utf-8",
                   r"maps/m\.yaml:9: node far: size dx must be at most 100000, not 1e\+200"),
    "x 1e200": (_with_node(IRST, "  far: {type: room, x: 1.0e+200, y: 0, size: [1, 1]}\n"), "utf-8",
                r"maps/m\.yaml:9: node far: x must be between -100000 and 100000, not 1e\+200"),
    "cost 1e300": (IRST.replace("costs: {crowding: 2.5}", "costs: {crowding: 1.0e+300}"), "utf-8",
                   r"maps/m\.yaml:\d+: arc east_n-x_ec: cost crowding must be at most 1e\+09, not 1e\+300"),
    "crowding_expiry 1e300": (IRST.replace("crowding_expiry: 120", "crowding_expiry: 1.0e+300"), "utf-8",
                              r"maps/m\.yaml:7: crowding_expiry must be at most 1e\+08, not 1e\+300"),
    "a file over the size limit": (IRST + "#" * MAX_BYTES + "\n", "utf-8",
                                   rf"maps/m\.yaml: map file is longer than {MAX_BYTES} bytes"),
}


@pytest.mark.parametrize("text, encoding, message", MAP_CASES.values(), ids=MAP_CASES)
def test_hostile_maps_give_one_line_naming_file_and_key(tmp_path, text, encoding, message):
    _files(tmp_path, map_text=text, encoding=encoding)
    with pytest.raises(MapFormatError) as err:
        load_map(tmp_path / "maps/m.yaml")
    assert _one_line(err)
    assert err.match(message)


def test_yaml_1_2_floats_are_numbers_in_maps(tmp_path):
    _files(tmp_path, map_text=_with_node(IRST, "  far: {type: room, x: 1e3, y: -2.5E-1, size: [2E0, 1.0e1]}\n"))
    m = load_map(tmp_path / "maps/m.yaml")
    assert node_get_geometry(m, "far") == ((1000.0, -0.25), (2.0, 10.0))


SCENARIO_CASES = {
    "latin-1 bytes": (SCENARIO + "description: café\n", "latin-1",
                      r"t\.yaml:7: scenario file is not UTF-8 text: byte 0xe9 at offset \d+ \(invalid continuation byte\)"),
    "50,000-deep nesting": (SCENARIO + "description: " + DEEP + "\n", "utf-8",
                            rf"t\.yaml:7: description\[0\].*: lists and mappings nest deeper than {MAX_DEPTH}"),
    "duplicate goal": (SCENARIO + "goal: coffee_machine\n", "utf-8",
                       r"t\.yaml:7: key 'goal' is written twice \(first at line 4\)"),
    "duplicate event key": (SCENARIO + "events:\n  - {at: 1, crowd: {node: central, people: 3, people: 900, "
                            "duration: 9}}\n", "utf-8",
                            r"t\.yaml:8: events\[0\]\.crowd: key 'people' is written twice \(first at line 8\)"),
    "a 5000-digit seed": (SCENARIO + "seed: " + "9" * 5000 + "\n", "utf-8",
                          r"t\.yaml:7: YAML does not parse: '9999.*' is not a valid integer"),
    "seed 2**64": (SCENARIO + f"seed: {2**64}\n", "utf-8",
                   rf"t\.yaml:7: seed: must be at most 4294967295, not {2**64}"),
    "time_limit 1e300": (SCENARIO.replace("time_limit: 100", "time_limit: 1.0e+300"), "utf-8",
                         r"t\.yaml:6: time_limit: must be at most 1e\+08, not 1e\+300"),
    "a crowd of a million": (SCENARIO + "events:\n  - {at: 1, crowd: {node: central, people: 1000000, "
                             "duration: 9}}\n", "utf-8",
                             r"t\.yaml:8: events\[0\]\.crowd\.people: must be at most 1000, not 1000000"),
    "an obstacle 1e200 wide": (SCENARIO + "events:\n  - {at: 1, fixed_obstacle: {point: [0.0, 14.0], "
                               "size: [1.0e+200, 1]}}\n", "utf-8",
                               r"t\.yaml:8: events\[0\]\.fixed_obstacle\.size: must be at most 100000, not 1e\+200"),
    "a duration of inf": (SCENARIO + "events:\n  - {at: 1, emergency_stop: {duration: .inf}}\n", "utf-8",
                          r"t\.yaml:8: events\[0\]\.emergency_stop\.duration: must be a number, not inf"),
}


@pytest.mark.parametrize("text, encoding, message", SCENARIO_CASES.values(), ids=SCENARIO_CASES)
def test_hostile_scenarios_give_one_line_naming_file_and_key(tmp_path, text, encoding, message):
    _files(tmp_path, scenario=text, encoding=encoding)
    with pytest.raises(ScenarioError) as err:
        load_scenario(tmp_path / "t.yaml")
    assert _one_line(err)
    assert err.match(message)


def test_a_map_error_reaches_the_scenario_with_the_map_file_and_key(tmp_path):
    _files(tmp_path, map_text=_with_node(IRST, FAR_NODE))
    with pytest.raises(ScenarioError, match=r"t\.yaml:2: map: .*maps/m\.yaml:9: node far: size dx must be at most"):
        load_scenario(tmp_path / "t.yaml")


def test_yaml_1_2_floats_are_numbers_in_scenarios(tmp_path):
    _files(tmp_path, scenario=SCENARIO.replace("time_limit: 100", "time_limit: 1e2")
           + "events:\n  - {at: 2.5E+1, emergency_stop: {duration: 5e0}}\n")
    sc = load_scenario(tmp_path / "t.yaml")
    assert sc.time_limit == 100.0 and (sc.events[0].at, sc.events[0].duration) == (25.0, 5.0)


def test_a_seed_given_on_the_command_line_has_the_scenario_seed_range(tmp_path):
    sc = load_scenario(_files(tmp_path) / "t.yaml")
    assert sc.with_overrides(seed=2**32 - 1).seed == 2**32 - 1
    with pytest.raises(ScenarioError, match=rf"^--seed: must be at most 4294967295, not {10**20}$"):
        sc.with_overrides(seed=10**20)


FAMILY_CASES = {
    "latin-1 bytes": (FAMILY.replace("random start and goal", "random départ"), "latin-1",
                      r"fam\.yaml:6: family file is not UTF-8 text: byte 0xe9 at offset \d+"),
    "duplicate key": (FAMILY + "time_limit: 1000\n", "utf-8",
                      r"fam\.yaml:\d+: key 'time_limit' is written twice \(first at line 10\)"),
    "duplicate nested key": (FAMILY.replace("    times: 1\n", "    times: 1\n    times: 2\n"), "utf-8",
                             r"fam\.yaml:\d+: disturbances\.landmark_miss: key 'times' is written twice"),
    "50,000-deep nesting": (FAMILY.replace("navlevel: smart", "navlevel: " + DEEP), "utf-8",
                            rf"fam\.yaml:11: navlevel\[0\].*: lists and mappings nest deeper than {MAX_DEPTH}"),
    "5000 emergency stops": (FAMILY.replace("count: {integers: [0, 1]}\n    at: {uniform: [5, 60]}",
                                            "count: {integers: [4000, 5000]}\n    at: {uniform: [5, 60]}"), "utf-8",
                             r"fam\.yaml: disturbances\.emergency_stop\.count\.integers: must be at most 1000"),
}


@pytest.mark.parametrize("text, encoding, message", FAMILY_CASES.values(), ids=FAMILY_CASES)
def test_hostile_families_give_one_line_naming_file_and_key(tmp_path, text, encoding, message):
    _files(tmp_path, family=text, encoding=encoding)
    with pytest.raises(FamilyError) as err:
        load_family(tmp_path / "fam.yaml")
    assert _one_line(err)
    assert err.match(message)


def test_small_aliases_and_merge_keys_still_load(tmp_path):
    text = SCENARIO + "events:\n  - &stop {at: 5, emergency_stop: {duration: 2}}\n  - {<<: *stop, at: 9}\n"
    _files(tmp_path, scenario=text)
    sc = load_scenario(tmp_path / "t.yaml")
    assert [(e.at, e.duration) for e in sc.events] == [(5.0, 2.0), (9.0, 2.0)]


# -- through the CLI, in a child process with bounded time and memory ---------------------------

def _limit_memory():
    two_gib = 2 * 1024**3
    resource.setrlimit(resource.RLIMIT_AS, (two_gib, two_gib))


def _tacnav(*args, cwd):
    proc = subprocess.run(
        [sys.executable, "-m", "reasoner.cli", *args], cwd=cwd, capture_output=True, text=True,
        timeout=120, preexec_fn=_limit_memory,
    )
    return proc.returncode, proc.stderr.strip()


CLI_CASES = {
    "alias bomb in a scenario's description": (
        dict(scenario=SCENARIO + f"description: {BOMB}\n"), "run", "t.yaml",
        rf"t\.yaml:7: description\[\d\].*: aliases stand for more than {ALIAS_BUDGET} nodes"),
    "alias bomb in a scenario's goal": (
        dict(scenario=SCENARIO.replace("goal: printer_ux", f"goal: {BOMB}")), "run", "t.yaml",
        rf"t\.yaml:4: goal\[\d\].*: aliases stand for more than {ALIAS_BUDGET} nodes"),
    "alias bomb in a map's crowding_expiry": (
        dict(map_text=IRST.replace("crowding_expiry: 120", f"crowding_expiry: {BOMB}")), "run", "t.yaml",
        rf"t\.yaml:2: map: .*maps/m\.yaml:7: crowding_expiry\[\d\].*: aliases stand for more than {ALIAS_BUDGET}"),
    "recursive alias in a scenario": (
        dict(scenario=SCENARIO.replace("goal: printer_ux", "goal: &g [*g]")), "batch", "t.yaml",
        r"t\.yaml:4: goal\[0\]: alias \*g refers to a node that contains it"),
    "alias bomb in a scenario, batch": (
        dict(scenario=SCENARIO + f"description: {BOMB}\n"), "batch", "t.yaml",
        rf"t\.yaml:7: description\[\d\].*: aliases stand for more than {ALIAS_BUDGET} nodes"),
    "latin-1 scenario": (
        dict(scenario=SCENARIO + "description: café\n", encoding="latin-1"), "run", "t.yaml",
        r"t\.yaml:7: scenario file is not UTF-8 text: byte 0xe9"),
    "deep scenario": (
        dict(scenario=SCENARIO + "description: " + DEEP + "\n"), "run", "t.yaml",
        r"t\.yaml:7: description\[0\].*: lists and mappings nest deeper than"),
    "huge size in a map": (
        dict(map_text=_with_node(IRST, FAR_NODE)), "run", "t.yaml",
        r"t\.yaml:2: map: .*maps/m\.yaml:9: node far: size dx must be at most 100000, not 1e\+200"),
    "duplicate goal": (
        dict(scenario=SCENARIO + "goal: coffee_machine\n"), "batch", "t.yaml",
        r"t\.yaml:7: key 'goal' is written twice \(first at line 4\)"),
    "alias bomb in a family": (
        dict(family=FAMILY.replace(FAMILY.splitlines()[5], f"description: {BOMB}")), "family", "fam.yaml",
        rf"fam\.yaml:6: description\[\d\].*: aliases stand for more than {ALIAS_BUDGET} nodes"),
    "latin-1 family": (
        dict(family=FAMILY.replace("random start and goal", "random départ"), encoding="latin-1"), "family",
        "fam.yaml", r"fam\.yaml:6: family file is not UTF-8 text: byte 0xe9"),
}


@pytest.mark.parametrize("files, command, target, message", CLI_CASES.values(), ids=CLI_CASES)
def test_hostile_yaml_through_the_cli_exits_2_with_one_line(tmp_path, files, command, target, message):
    import re

    _files(tmp_path, **files)
    out = tmp_path / "out"
    if command == "run":
        args = ["run", target, "--out", str(out), "--quiet"]
    elif command == "batch":
        args = ["batch", target, "--out", str(out), "--quiet"]
    else:
        args = ["batch", "--family", target, "--seeds", "1", "--out", str(out), "--quiet"]
    code, err = _tacnav(*args, cwd=tmp_path)
    assert code == 2, err[-2000:]
    assert "Traceback" not in err and "\n" not in err, err[-2000:]
    assert re.search(message, err), err
    assert not out.exists()  # nothing ran, nothing was written


@pytest.mark.parametrize("text, message", [
    ("a: " + DEEP + "\n", rf"f\.yaml:1: a\[0\].*: lists and mappings nest deeper than {MAX_DEPTH} levels"),
    ("a: 1\ndescription: " + BOMB + "\n", rf"f\.yaml:2: description\[\d\].*: aliases stand for more than {ALIAS_BUDGET}"),
    ("a: &a {b: *a}\n", r"f\.yaml:1: a\.b: alias \*a refers to a node that contains it"),
    ("goal: a\ngoal: b\n", r"f\.yaml:2: key 'goal' is written twice \(first at line 1\)"),
])
def test_the_limits_hold_with_pyyamls_own_parser_too(monkeypatch, text, message):
    """Without libyaml (PyYAML's pure-Python parser, whose composer recurses), the same limits and messages."""
    import yaml

    from planning import yamlio

    pure = type("PurePythonLoader", (yaml.SafeLoader,), {k: v for k, v in vars(yamlio.SafeYamlLoader).items()
                                                         if k.startswith("yaml_")})
    monkeypatch.setattr(yamlio, "SafeYamlLoader", pure)
    assert yamlio.load_text("x: [1e3, {<<: {y: 2}}]\n") == {"x": [1000.0, {"y": 2}]}
    with pytest.raises(MapFormatError, match=message):
        yamlio.load_text(text, "f.yaml")
