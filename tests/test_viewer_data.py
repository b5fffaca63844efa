"""What run.html is made of, without a browser: the recording leaves the run as it was, the events of a
live view tell the whole trace, the page stays small, the live server only listens on loopback and stops."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from reasoner.run import viewer
from reasoner.run.display import TraceNode
from reasoner.run.live import HOST, Feed, LiveServer, follow_file

ROOT = Path(__file__).resolve().parent.parent
REF = json.loads((ROOT / "tests" / "data" / "trajectories" / "irst_printer.json").read_text())


def test_a_recorded_run_with_live_events_is_the_run_without_them(tmp_path):
    """The recorder and the trace watch only read: same result as the reference, same poses, whole trace."""
    from reasoner.run.runner import run_scenario

    events = []
    result = run_scenario(ROOT / "scenarios" / "irst_printer.yaml", out_dir=tmp_path, emit=events.append)
    want = REF["result"]
    got = {k: v for k, v in result.items() if k not in ("wall_time", "trace_text", "out_dir")}
    assert {k: v for k, v in got.items() if k != "distance"} == {k: v for k, v in want.items() if k != "distance"}
    assert events[0]["k"] == "init" and events[-1] == {"k": "end", "result": json.loads(json.dumps(
        {k: v for k, v in result.items() if k not in ("trace_text", "out_dir")}))}
    poses = [row[1:] for e in events if e["k"] == "traj" for row in e["rows"]]
    assert len(poses) == len(REF["trajectory"])
    assert max(abs(a - b) for p, q in zip(poses, REF["trajectory"]) for a, b in zip(p[:2], q[:2])) <= 0.021
    # the trace as the live view saw it is the run's trace
    seen = {}
    for e in events:
        if e["k"] == "open":
            seen[e["n"]["id"]] = {"outcome": "running", "s0": e["n"]["s0"], "s1": None, "name": e["n"]["name"]}
        elif e["k"] == "close":
            seen[e["n"]["id"]].update(outcome=e["n"]["outcome"], s1=e["n"]["s1"])
    page = json.loads(_data_of((tmp_path / "run.html").read_text()))
    assert [(i, n["outcome"], n["s0"], n["s1"]) for i, n in sorted(seen.items())] == \
        [(n["id"], n["outcome"], n["s0"], n["s1"]) for n in page["trace"]]
    # plans with the time they were made at; the steps with theirs
    assert [(p["at"], p["path"]) for p in page["plans"]] == [(0.1, want["planned_paths"][0]),
                                                              (27.2, want["planned_paths"][1])]
    assert [e["text"] for e in events if e["k"] == "step"] == [s[1] for s in page["steps"]]
    assert page["failures"][0]["kind"] == "obstacle" and page["failures"][0]["at"] == 25.9
    # samples every 0.5 s: the sonar ranges with the pose they were cast from, people (none here)
    ts = [s[0] for s in page["samples"]]
    assert ts[:3] == [0.1, 0.5, 1.0] and ts[-1] == result["sim_time"]  # from the first reading, at the first tick
    assert all(len(s[4]) == 16 and s[5] == [] for s in page["samples"])
    near_obstacle = next(s for s in page["samples"] if s[0] == 25.5)
    assert min(near_obstacle[4]) < 1.0  # the obstacle ahead, seen by the sonar


def _data_of(html: str) -> str:
    start = html.index('<script type="application/json" id="tacnav-data">') + len(
        '<script type="application/json" id="tacnav-data">')
    return html[start:html.index("</script>", start)]


def test_a_ten_minute_run_page_stays_under_a_few_megabytes():
    """At the recorder's rates (a pose per tick, a sample per SAMPLE_EVERY s) and the trace's bounds."""
    import re

    from navlevel.world import TICKS_PER_SECOND
    from planning import load_map
    from reasoner.prolog import DIR as PROLOG_DIR
    from reasoner.run.recording import SAMPLE_EVERY

    bounds = re.search(r"^trace_bounds_\((\d+), (\d+), (\d+)\)\.", (PROLOG_DIR / "trace.pl").read_text(), re.M)
    max_nodes = sum(int(b) for b in bounds.groups())  # the first, the last and their ancestors
    seconds = 600
    m = load_map(ROOT / "scenarios" / "maps" / "irst.yaml")
    static = {"title": "t", "map": viewer.map_data(m), "colours": {}, "sonar": {}}
    traj = [(i / TICKS_PER_SECOND, 12.345678 + i * 1e-3, -3.456789, 1.234567)
            for i in range(seconds * TICKS_PER_SECOND + 1)]
    samples = [[i * SAMPLE_EVERY, 12.345, -3.456, 1.234, [4.321] * 16, [10.123, -5.432] * 10]
               for i in range(round(seconds / SAMPLE_EVERY) + 1)]
    trace = [TraceNode(i, max(0, i - 1) if i % 7 else 1, "wait_navigation", "success" + ", node_name" * 12,
                       "failure", "obstacle(x_wc, west_n1)", i * 0.12, i * 0.12 + 0.1, 0.0, 0.0)
             for i in range(1, max_nodes + 1)]
    steps = [f"[{i:7.1f}s] navigation started along [x_wc, central, x_ec, east_n, x_ne, north]" for i in range(seconds)]
    data = viewer.run_data(static, trajectory=traj, samples=samples, trace=trace, steps=steps,
                           record={"failures": [{"kind": "obstacle", "at": 1.0, "x": 0, "y": 0}] * 50})
    size = len(viewer.run_html(data).encode("utf-8"))
    assert size < 3_000_000, size


def test_page_data_cannot_end_its_script_element():
    html = viewer.run_html({"title": "x", "steps": [[0.0, "</script><script>alert(1)</script>"]]})
    assert html.count("</script>") == 2  # the page's own two elements
    assert json.loads(_data_of(html))["steps"][0][1] == "</script><script>alert(1)</script>"


def _get(url, headers=None, timeout=5):
    req = urllib.request.Request(url, headers=headers or {})
    with urllib.request.urlopen(req, timeout=timeout) as r:
        return r.status, r.headers.get("Content-Type"), r.read().decode()


def test_live_server_serves_the_page_and_every_event_on_loopback_then_stops():
    feed = Feed()
    server = LiveServer(feed, title="a live run")
    try:
        assert server._httpd.server_address[0] == HOST == "127.0.0.1"
        status, kind, page = _get(server.url)
        assert status == 200 and kind.startswith("text/html") and "<title>a live run</title>" in page
        with pytest.raises(urllib.error.HTTPError) as refused:  # a name rebound to 127.0.0.1 by a web page
            _get(server.url + "events", headers={"Host": f"example.org:{server.port}"})
        assert refused.value.code == 403
        for i in range(3):
            feed.publish({"k": "step", "t": float(i), "text": f"step {i}"})
        got = []

        def read():
            with urllib.request.urlopen(server.url + "events", timeout=10) as r:
                got.append(r.read().decode())

        reader = threading.Thread(target=read)
        reader.start()
        assert server.wait_for_page(10)
        feed.publish({"k": "end", "result": {}})
        server.close()
        reader.join(10)
        text = got[0]
        assert [ln for ln in text.splitlines() if ln.startswith("id: ")] == ["id: 0", "id: 1", "id: 2", "id: 3"]
        assert '"text":"step 2"' in text and text.rstrip().endswith('data: {"k":"end","result":{}}')
        with pytest.raises(urllib.error.URLError):
            _get(server.url, timeout=2)
    finally:
        server.close()


def test_a_reconnecting_page_gets_the_events_after_the_last_it_saw():
    feed = Feed()
    for i in range(5):
        feed.publish({"k": "step", "t": float(i), "text": str(i)})
    feed.close()
    with LiveServer(feed) as server:
        _, _, text = _get(server.url + "events", headers={"Last-Event-ID": "2"})
    assert [ln for ln in text.splitlines() if ln.startswith("id: ")] == ["id: 3", "id: 4"]


def test_follow_file_reads_whole_lines_only(tmp_path):
    path = tmp_path / "events.jsonl"
    path.write_text('{"k": "step", "t": 0, "text": "a"}\nnot json\n{"k": "st')
    feed = Feed()
    done = threading.Event()
    thread = follow_file(path, feed, done=done)
    with open(path, "a") as f:
        f.write('ep", "t": 1, "text": "b"}\n')
    done.set()
    thread.join(10)
    events, _ = feed.read(0, 0)
    assert [json.loads(e)["text"] for e in events] == ["a", "b"]


@pytest.mark.parametrize("argv, message", [
    (["shell", "--map", "scenarios/maps/irst.yaml", "--view"], "tacnav shell: --view needs --scenario"),
    (["run", "scenarios/plain.yaml", "--view", "--view-wait", "-1"], "'-1' is not a finite number of seconds"),
], ids=["shell-view-without-scenario", "negative-view-wait"])
def test_view_options_refuse_bad_input_in_one_line(argv, message):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", *argv], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert proc.returncode == 2
    assert message in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr


def test_report_writes_the_index_linking_each_run_page_made(tmp_path):
    from reasoner.batch.store import ResultStore

    with ResultStore(tmp_path) as store:
        for i, outcome in enumerate(["success", "failure", "success"], start=1):
            store.put({"run_id": f"plain-reactive-{i}", "scenario": "plain", "strategy": "strategies/reactive.pl",
                       "seed": i, "outcome": outcome, "reason": "no_path(a, b)" if outcome == "failure" else "",
                       "sim_time": 30.0 + i, "distance": 20.0, "replans": 0, "navigations": 1, "failures": []})
    for sub, rid in (("runs", "plain-reactive-1"), ("replay", "plain-reactive-2")):
        (tmp_path / sub / rid).mkdir(parents=True)
        (tmp_path / sub / rid / "run.html").write_text("<!DOCTYPE html>")
    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", "report", str(tmp_path)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert f"{tmp_path / 'index.html'}" in proc.stderr
    page = (tmp_path / "index.html").read_text()
    runs = json.loads(_data_of(page))["runs"]
    assert [(r["run_id"], r["outcome"], r["reason_kind"], r["link"]) for r in runs] == [
        ("plain-reactive-1", "success", "-", "runs/plain-reactive-1/run.html"),
        ("plain-reactive-2", "failure", "no_path", "replay/plain-reactive-2/run.html"),
        ("plain-reactive-3", "success", "-", ""),
    ]
    assert "<h2>Per strategy</h2>" in page and "<td>reactive</td>" in page


def test_a_live_view_is_told_a_bounded_number_of_trace_nodes(engine, monkeypatch):
    from reasoner.run import recording

    monkeypatch.setattr(recording, "LIVE_NODES", 4)
    events = []
    with recording.watch_trace(engine, events.append):
        engine.query_once("tactic_trace:trace_reset, forall(between(1, 5, _), (tactic(true) then tactic(true)))")
    opens = [e["n"]["id"] for e in events if e["k"] == "open"]
    closes = [e["n"]["id"] for e in events if e["k"] == "close"]
    assert opens == [1, 2, 3, 4] and sorted(closes) == [1, 2, 3, 4]
    assert [e for e in events if e["k"] == "trace_cut"] == [{"k": "trace_cut", "after": 4}]
    events.clear()
    engine.query_once("tactic(true) then tactic(true)")  # not watched any more
    assert events == []


def test_a_replayed_run_gets_its_page_linked_from_the_batch_index(tmp_path):
    from reasoner.batch.plan import plan_runs, run_batch

    specs = plan_runs([str(ROOT / "scenarios" / "plain.yaml")], seeds=[1], wall_limit=60)
    run_batch(specs, tmp_path, workers=1, progress=False, echo=lambda line: None)
    (run_id,) = [s.run_id for s in specs]
    before = json.loads(_data_of((tmp_path / "index.html").read_text()))["runs"]
    assert [(r["run_id"], r["outcome"], r["link"]) for r in before] == [(run_id, "success", "")]  # no pictures
    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", "replay", str(tmp_path), run_id, "--quiet"],
                          cwd=ROOT, capture_output=True, text=True, timeout=180, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "replay" / run_id / "run.html").is_file()
    after = json.loads(_data_of((tmp_path / "index.html").read_text()))["runs"]
    assert [r["link"] for r in after] == [f"replay/{run_id}/run.html"]
