"""tacnav map (check, show, export, import) and tacnav family show, through the command's entry point."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from planning.formats import map_to_dict
from planning.map import load_map
from reasoner.batch.family import load_family
from reasoner.cli import main
from reasoner.cli.map import show_figure
from reasoner.run.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
IRST = ROOT / "scenarios/maps/irst.yaml"
FAMILY = ROOT / "scenarios/families/irst_disturbed.yaml"
DATA = Path(__file__).parent / "data" / "formats"

BAD_MAP = """\
name: bad
nodes:
  a: {type: room, x: 0, y: 0, size: [2, 2]}
  b: {type: hall, x: 2, y: 0, size: [2, 2]}
  c: {type: corridor, x: 0, y: 2, size: [2, 2]}
arcs:
  - {from: a, to: c, type: door, width: 5}
  - {from: a, to: zz, type: open}
"""


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# -- map check ---------------------------------------------------------------------------


def test_map_check_prints_every_problem_and_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD_MAP)
    code, out, err = run(capsys, "map", "check", IRST, bad)
    assert code == 2
    assert f"{IRST}: ok, map irst: 18 nodes, 18 arcs, 8 objects" in out
    assert err.splitlines() == [
        f"{bad}:4: node b: unknown node type 'hall' (known: corridor, open_space, room, cross)",
        f"{bad}:7: arc a-c: the areas of a and c must share a boundary of at least 5 m, but they share only 2.00 m",
        f"{bad}:8: arc a-zz: node 'zz' does not exist",
        f"{bad}: 3 problems",
    ]


def test_map_check_exits_0_when_every_file_is_valid(capsys):
    code, out, err = run(capsys, "map", "check", IRST, ROOT / "scenarios/maps/building300.yaml")
    assert code == 0 and err == "" and out.count(": ok, map ") == 2


def test_map_check_of_a_missing_file_or_bad_yaml_is_one_problem(tmp_path, capsys):
    broken = tmp_path / "broken.yaml"
    broken.write_text("nodes: [1, 2\n")
    code, out, err = run(capsys, "map", "check", tmp_path / "none.yaml", broken)
    assert code == 2 and out == ""
    lines = err.splitlines()
    assert lines[0] == f"{tmp_path / 'none.yaml'}: cannot read map file (No such file or directory)"
    assert lines[2].startswith(f"{broken}:2: YAML does not parse")


def test_map_check_of_a_foreign_file_checks_its_import(capsys):
    code, out, err = run(capsys, "map", "check", "--format", "tmap2", DATA / "ward.tmap2", DATA / "waypoints.tmap2")
    assert code == 2
    assert "ward.tmap2: ok, map ward: 3 nodes, 2 arcs" in out
    assert "waypoints.tmap2:27: arc wayPoint1-wayPoint2:" in err


# -- map export / import ---------------------------------------------------------------------


@pytest.mark.parametrize("fmt, suffix", [("nav2-route", ".geojson"), ("tmap2", ".tmap2"), ("pyrobosim", ".yaml")])
def test_export_then_import_gives_the_same_map(fmt, suffix, tmp_path, capsys):
    out = tmp_path / f"irst{suffix}"
    code, _, err = run(capsys, "map", "export", IRST, "--format", fmt, "-o", out)
    assert code == 0 and f"wrote {out}" in err
    back = tmp_path / "back.yaml"
    code, _, err = run(capsys, "map", "import", out, "--format", fmt, "-o", back)
    assert code == 0, err
    assert map_to_dict(load_map(back)) == map_to_dict(load_map(IRST))
    code, out_text, _ = run(capsys, "map", "check", back)
    assert code == 0


def test_export_without_out_writes_to_stdout(capsys):
    code, out, _ = run(capsys, "map", "export", IRST, "--format", "nav2-route")
    assert code == 0 and json.loads(out)["type"] == "FeatureCollection"


def test_import_of_a_sample_notes_what_it_leaves_out(tmp_path, capsys):
    out = tmp_path / "house.yaml"
    code, _, err = run(capsys, "map", "import", DATA / "house_world.yaml", "--format", "pyrobosim", "-o", out)
    assert code == 0
    assert "tacnav map import: note: object 3 ('water'): its parent is a choice of locations, left out" in err
    m = load_map(out)
    assert m.name == "small_house" and "hall_kitchen_bathroom" in m.graph


def test_import_of_a_bad_file_exits_2_with_one_line_and_keeps_the_old_output(tmp_path, capsys):
    out = tmp_path / "kept.yaml"
    out.write_text("old contents\n")
    code, stdout, err = run(capsys, "map", "import", DATA / "waypoints.tmap2", "--format", "tmap2", "-o", out)
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and err.startswith("tacnav map import: ")
    assert "waypoints.tmap2:27: arc wayPoint1-wayPoint2" in err
    assert out.read_text() == "old contents\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.yaml"]  # no temporary file left


def test_export_of_an_invalid_map_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD_MAP)
    code, out, err = run(capsys, "map", "export", bad, "--format", "tmap2", "-o", tmp_path / "x.tmap2")
    assert code == 2 and "node b: unknown node type 'hall'" in err
    assert not (tmp_path / "x.tmap2").exists()


def test_an_unknown_format_is_an_argument_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["map", "export", str(IRST), "--format", "osm"])
    assert info.value.code == 2
    assert "invalid choice: 'osm'" in capsys.readouterr().err


# -- map show ------------------------------------------------------------------------------


def test_map_show_writes_the_map_with_objects_and_landmarks_labelled(tmp_path, capsys):
    out = tmp_path / "map.png"
    code, stdout, _ = run(capsys, "map", "show", IRST, "-o", out)
    assert code == 0 and stdout.strip() == f"wrote {out}"
    pixels = np.asarray(Image.open(out).convert("RGB"))
    assert pixels.shape[0] == 900
    m = load_map(IRST)
    fig = show_figure(m)
    texts = " ".join(t.get_text() for t in fig.axes[0].texts)
    for name in [*m.objects, "desk", "sign_wc", "sign_nw", "sign_ne", "sign_ec"]:
        assert name in texts, name
    assert set(m.graph.nodes) <= {t.get_text() for t in fig.axes[0].texts}


def test_map_show_of_an_invalid_map_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD_MAP)
    code, _, err = run(capsys, "map", "show", bad, "-o", tmp_path / "map.png")
    assert code == 2 and "unknown node type 'hall'" in err
    assert not (tmp_path / "map.png").exists()


# -- family show -----------------------------------------------------------------------------


def test_family_show_prints_the_scenarios_each_seed_draws(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    code, out, err = run(capsys, "family", "show", FAMILY, "--seeds", "1-3")
    assert code == 0, err
    docs = list(yaml.safe_load_all(out))
    fam = load_family(FAMILY)
    assert [d["seed"] for d in docs] == [1, 2, 3]
    for d in docs:
        drawn = fam.draw(d["seed"])
        assert {k: v for k, v in d.items() if k != "map"} == {k: v for k, v in drawn.items() if k != "map"}
        assert (ROOT / d["map"]).resolve() == (fam.base_dir / drawn["map"]).resolve()


def test_family_show_writes_scenario_files_that_load_as_the_draws(tmp_path, capsys):
    out = tmp_path / "drawn"
    code, stdout, err = run(capsys, "family", "show", FAMILY, "--seeds", "4,7", "-o", out)
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["irst_disturbed_4.yaml", "irst_disturbed_7.yaml"]
    fam = load_family(FAMILY)
    for seed in (4, 7):
        sc = load_scenario(out / f"irst_disturbed_{seed}.yaml")
        want = fam.scenario(seed)
        assert (sc.name, sc.start, sc.goal, sc.seed, sc.events, sc.strategy) == \
            (want.name, want.start, want.goal, want.seed, want.events, want.strategy)


@pytest.mark.parametrize("seeds, message", [("5-1", "the range 5-1 goes down"), ("a", "'a' is not a seed")])
def test_family_show_refuses_bad_seeds(seeds, message, capsys):
    code, out, err = run(capsys, "family", "show", FAMILY, "--seeds", seeds)
    assert code == 2 and out == "" and message in err


def test_family_show_of_a_bad_family_exits_2(tmp_path, capsys):
    bad = tmp_path / "fam.yaml"
    bad.write_text(f"map: {IRST}\nstart: reception\ngoal: nowhere\n")
    code, out, err = run(capsys, "family", "show", bad)
    assert code == 2 and "goal: 'nowhere' is neither a node nor an object" in err
