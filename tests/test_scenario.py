"""Scenario files: the shipped ones load, and every mistake is one line naming the file and key."""

from pathlib import Path

import pytest

from navlevel.events import Crowd, EmergencyStop, FixedObstacle, LandmarkMiss
from reasoner.run.scenario import SHIPPED_STRATEGIES, ScenarioError, load_scenario, scenario_from_dict

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_shipped_scenario_loads(path):
    sc = load_scenario(path)
    assert sc.name == path.stem
    assert sc.strategy.is_file() and sc.strategy.parent == SHIPPED_STRATEGIES
    nodes = sc.goal_node if isinstance(sc.goal_node, list) else [sc.goal_node]  # a goal list: one node per stop
    assert all(n in sc.map.graph for n in nodes) and sc.start in sc.map.graph


def test_irst_printer_fields():
    sc = load_scenario(ROOT / "scenarios/irst_printer.yaml")
    assert (sc.start, sc.goal, sc.goal_node) == ("reception", "printer_ux", "printer_room")
    assert sc.strategy.name == "reactive.pl" and sc.entry == "navigate_to"
    assert (sc.seed, sc.time_limit, sc.navlevel) == (7, 400.0, "smart")
    assert sc.events == [FixedObstacle(at=0.0, arc=("x_wc", "west_n1"), where=0.3)]


def test_event_kinds_become_navlevel_events(tmp_path):
    data = _base()
    data["events"] = [
        {"at": 40, "crowd": {"node": "central", "people": 6, "duration": 90}},
        {"at": 50, "crowd": {"node": "central", "people": 2, "duration": 9, "ignores_beeper": True}},
        {"at": 25, "emergency_stop": {"duration": 5}},
        {"landmark_miss": {"node": "x_ec", "probability": 1.0, "times": 1}},
        {"at": 3, "fixed_obstacle": {"point": [0.0, 14.0], "size": [0.5, 0.5]}},
    ]
    sc = scenario_from_dict(data, source="s.yaml", base_dir=ROOT / "scenarios")
    assert sc.events == [
        Crowd(at=40.0, node="central", people=6, duration=90.0),
        Crowd(at=50.0, node="central", people=2, duration=9.0, ignores_beeper=True),
        EmergencyStop(at=25.0, duration=5.0),
        LandmarkMiss(node="x_ec", probability=1.0, times=1),
        FixedObstacle(at=3.0, point=(0.0, 14.0), size=(0.5, 0.5)),
    ]


def test_overrides_pick_a_shipped_strategy_by_name():
    sc = load_scenario(ROOT / "scenarios/plain.yaml").with_overrides(strategy="reactive.pl", seed=99)
    assert sc.strategy == SHIPPED_STRATEGIES / "reactive.pl" and sc.seed == 99


def _base():
    return {"name": "t", "map": "maps/irst.yaml", "start": "reception", "goal": "printer_ux",
            "strategy": "reactive.pl", "time_limit": 100}


BAD = [
    ({"colour": "red"}, "unknown key 'colour'"),
    ({"start": "lobby"}, "start: unknown node 'lobby'"),
    ({"goal": "fax_machine"}, "goal: 'fax_machine' is neither a node nor an object"),
    ({"strategy": "nosuch.pl"}, "strategy: strategy file 'nosuch.pl' not found"),
    ({"navlevel": "clever"}, "navlevel: 'clever' is not one of smart, dumb"),
    ({"seed": -1}, "seed: must not be negative"),
    ({"seed": 1.5}, "seed: must be an integer"),
    ({"time_limit": 0}, "time_limit: must be positive"),
    ({"map": "maps/none.yaml"}, "map: file 'maps/none.yaml' not found"),
    ({"entry": "Navigate"}, "entry: 'Navigate' is not a predicate name"),
    ({"events": [{"at": 200, "emergency_stop": {"duration": 5}}]}, "events[0].at: 200 s is outside the time limit"),
    ({"events": [{"at": 1, "crowd": {"node": "centrl", "people": 3, "duration": 9}}]},
     "events[0].crowd.node: unknown node 'centrl'"),
    ({"events": [{"at": 1, "crowd": {"node": "central", "people": 3}}]}, "events[0].crowd: missing key 'duration'"),
    ({"events": [{"at": 1, "fixed_obstacle": {"arc": ["x_wc", "north"]}}]},
     "events[0].fixed_obstacle.arc: no arc between 'x_wc' and 'north'"),
    ({"events": [{"at": 1, "fixed_obstacle": {"arc": ["x_wc", "west_n1"], "where": 1.5}}]},
     "events[0].fixed_obstacle.where: must be between 0 and 1"),
    ({"events": [{"at": 1, "fixed_obstacle": {"arc": ["x_wc", "west_n1"], "colour": 1}}]},
     "events[0].fixed_obstacle: unknown key 'colour'"),
    ({"events": [{"at": 1, "crowd": {"node": "central", "people": 3, "duration": 9, "ignores_beeper": "yes"}}]},
     "events[0].crowd.ignores_beeper: must be true or false"),
    ({"events": [{"at": 1, "flood": {}}]}, "events[0]: needs exactly one event kind"),
    ({"events": [{"at": 1, "landmark_miss": {"node": "x_wc"}}]}, "events[0].at: a landmark_miss holds for the whole run"),
    ({"events": [{"at": 1, "crowd": {"node": "x_wc", "people": 30, "duration": 9}}]},
     "events[0].crowd: Crowd.people: 30 people do not fit in 'x_wc'"),
    ({"events": [{"landmark_miss": {"node": "central"}}]},
     "events[0].landmark_miss: LandmarkMiss.node: 'central' is a corridor, not a cross"),
    ({"events": [{"landmark_miss": {"node": "x_wc", "probability": 2}}]},
     "events[0].landmark_miss.probability: must be between 0 and 1"),
]


@pytest.mark.parametrize("change, message", BAD, ids=[m for _, m in BAD])
def test_bad_scenarios_name_file_and_key(tmp_path, change, message):
    data = {**_base(), **change}
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data, source="bad.yaml", base_dir=ROOT / "scenarios")
    text = str(err.value)
    assert text.startswith("bad.yaml: ") and message in text and "\n" not in text


def test_unparsable_yaml_names_the_line(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("name: broken\nmap: maps/irst.yaml\nstart: [reception\n")
    with pytest.raises(ScenarioError, match=r"broken\.yaml:\d+: YAML does not parse"):
        load_scenario(p)


def test_a_run_parses_its_map_once_and_runs_do_not_share_it(tmp_path, monkeypatch):
    import planning.map as pmap
    from reasoner.run.runner import run_scenario

    parsed = []
    build = pmap.map_from_dict   # what load_map parses the file into and validates
    monkeypatch.setattr(pmap, "map_from_dict", lambda data, source=None: parsed.append(source) or build(data, source=source))
    sc = load_scenario(ROOT / "scenarios/irst_printer.yaml")
    first = run_scenario(sc, out_dir=tmp_path / "a", pictures=False)
    assert parsed == [str(ROOT / "scenarios/maps/irst.yaml")]  # once, for the scenario's validation
    # the run cut an arc in its map; neither the scenario's map nor the next run sees it
    assert first["inaccessible_arcs"] == [["west_n1", "x_wc"]]
    assert all(acc for *_, acc in sc.map.graph.edges(data="accessible"))
    assert all(not e["failures"] and not e["overrides"] for *_, e in sc.map.graph.edges(data=True))
    second = run_scenario(sc, out_dir=tmp_path / "b", pictures=False)
    drop = ("wall_time", "out_dir", "trace_text")
    assert {k: v for k, v in second.items() if k not in drop} == {k: v for k, v in first.items() if k not in drop}
    assert len(parsed) == 1


# -- strategy paths: one rule (reasoner.run.scenario.resolve_strategy) ----------------------


def test_a_bare_strategy_name_is_the_shipped_strategy(tmp_path):
    from reasoner.run.scenario import SHIPPED_STRATEGIES, resolve_strategy

    assert resolve_strategy("reactive.pl", tmp_path, source="--strategy") == SHIPPED_STRATEGIES / "reactive.pl"
    assert resolve_strategy("strategies/reactive.pl", tmp_path, source="x") == SHIPPED_STRATEGIES / "reactive.pl"
    mine = tmp_path / "mine.pl"          # not a shipped name: relative to the base folder
    mine.write_text("")
    assert resolve_strategy("mine.pl", tmp_path, source="x") == mine.resolve()


def test_a_relative_strategy_path_is_relative_to_the_base_folder(tmp_path):
    from reasoner.run.scenario import resolve_strategy

    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "s.pl").write_text("")
    assert resolve_strategy("sub/s.pl", tmp_path, source="x") == (tmp_path / "sub" / "s.pl").resolve()
    assert resolve_strategy(str(tmp_path / "sub" / "s.pl"), Path("/"), source="x") == (tmp_path / "sub" / "s.pl")


def test_a_missing_strategy_file_is_named(tmp_path):
    from reasoner.run.scenario import ScenarioError, resolve_strategy

    with pytest.raises(ScenarioError, match=r"^--strategy: strategy file 'sub/nosuch\.pl' not found "
                                            r"\(shipped strategies: .*reactive\.pl"):
        resolve_strategy("sub/nosuch.pl", tmp_path, source="--strategy")


def test_the_cli_commands_resolve_strategies_by_the_same_rule(tmp_path):
    """tacnav check and tacnav shell --strategy: a bare name is the shipped strategy, whatever the folder."""
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", "check", "reactive.pl", "--quiet"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert (proc.returncode, proc.stderr) == (0, "")
    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", "shell", "--strategy", "reactive.pl", "--quiet"],
                          cwd=tmp_path, input="halt.\n", capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "strategy reactive.pl: entries navigate_to/1" in proc.stdout
