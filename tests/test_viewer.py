"""run.html, index.html and the live view, checked in a real headless browser (Debian's chromium, driven by playwright).

One short run (the IRST printer scenario, 110 s simulated) is made once for the module; its page is
checked against what the run recorded elsewhere: the robot's poses in
``tests/data/trajectories/irst_printer.json`` (the reference of ``tests/test_trajectories.py``), the
trace tree in ``trace.txt``, the steps in ``steps.txt``.

``make setup`` installs chromium (apt-get) and playwright (the test extra); playwright drives the
system browser, it downloads none. To remake the README's screenshot (``docs/run_html.png``)::

    PYTHONPATH=$PWD .venv/bin/python tests/test_viewer.py --screenshot
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path

import pexpect
import pytest

ROOT = Path(__file__).resolve().parent.parent
_REF = json.loads((ROOT / "tests" / "data" / "trajectories" / "irst_printer.json").read_text())
REF, REF_RESULT = _REF["trajectory"], _REF["result"]
TACNAV = [sys.executable, "-m", "reasoner.cli"]
PROMPT = r"\?- "
#: 2 cm, the tolerance of tests/test_trajectories.py, plus the page's 1 mm rounding
TOLERANCE = 0.021
SCREENSHOT = ROOT / "docs" / "run_html.png"


def chromium_path() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.fail("chromium is not installed: `make setup` installs Debian's chromium (apt-get install chromium)")
    return path


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), args=["--no-sandbox", "--disable-gpu"])
        yield b
        b.close()


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """One run of scenarios/irst_printer.yaml with its pictures, run.html among them."""
    from reasoner.run.runner import run_scenario

    out = tmp_path_factory.mktemp("irst_printer")
    result = run_scenario(ROOT / "scenarios" / "irst_printer.yaml", out_dir=out)
    assert result["outcome"] == "success"
    return out


class Page:
    """A page opened in the browser, with the console errors it printed."""

    def __init__(self, browser, url, size=(1400, 850)):
        self.errors: list[str] = []
        self.page = browser.new_page(viewport={"width": size[0], "height": size[1]})
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(url)

    def robot(self) -> tuple[float, float]:
        loc = self.page.locator("#robot")
        return float(loc.get_attribute("cx")), float(loc.get_attribute("cy"))

    def slider(self) -> float:
        return float(self.page.locator("#time").input_value())

    def close(self):
        self.page.close()


@pytest.fixture
def run_page(browser, run_dir):
    page = Page(browser, (run_dir / "run.html").as_uri())
    yield page
    page.close()


def _move_slider(page: Page, t: float) -> None:
    """As a person would: focus the slider, then the arrow keys (one 0.1 s step each) from its start."""
    slider = page.page.locator("#time")
    slider.focus()
    page.page.keyboard.press("Home")
    steps = round(t * 10)
    for _ in range(steps // 100):
        page.page.keyboard.press("PageUp")  # a bigger step (in Chromium, a tenth of the span)
    now = page.slider()
    for _ in range(200):  # a bound: a slider that does not move fails the test below, never hangs it
        if round(now * 10) == steps:
            break
        page.page.keyboard.press("ArrowRight" if round(now * 10) < steps else "ArrowLeft")
        now = page.slider()


def _wait_render(page: Page) -> None:
    page.page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def test_run_page_loads_from_the_file_system_without_console_errors(run_page, run_dir):
    p = run_page.page
    assert p.locator("#title").inner_text() == "irst_printer, reactive.pl, seed 7"
    assert p.locator("#outcome").inner_text() == "success"
    steps = (run_dir / "steps.txt").read_text().splitlines()
    assert p.locator("#steps li").count() == len(steps)
    trace = (run_dir / "trace.txt").read_text().splitlines()
    assert p.locator(".tn").count() == len(trace)
    assert p.locator("#map rect[data-node]").count() == 18
    assert p.locator("#failures .failure").count() == 1 and p.locator("#plans .plan").count() == 2
    html = (run_dir / "run.html").read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html)  # nothing fetched from a network
    assert run_page.errors == []


@pytest.mark.parametrize("t", [0.0, 26.0, 61.3, 110.3])
def test_moving_the_slider_moves_the_robot_to_the_recorded_pose(run_page, t):
    _move_slider(run_page, t)
    _wait_render(run_page)
    assert run_page.slider() == pytest.approx(t)
    x, y, _ = REF[round(t * 10)]
    rx, ry = run_page.robot()
    assert abs(rx - x) <= TOLERANCE and abs(ry - y) <= TOLERANCE, (t, (rx, ry), (x, y))
    assert run_page.page.locator("#clock").inner_text() == f"t = {t:.1f} s"
    assert run_page.errors == []


def _trace_line(run_dir, prefix):
    for line in (run_dir / "trace.txt").read_text().splitlines():
        label = line.lstrip("│├└─ ")
        if label.startswith(prefix):
            s0, s1 = re.search(r"\[sim ([0-9.]+)-([0-9.]+) s", line).groups()
            return label, float(s0), float(s1)
    raise AssertionError(f"no {prefix} in trace.txt")


def test_clicking_a_trace_node_moves_the_slider_to_its_start(run_page, run_dir):
    label, s0, s1 = _trace_line(run_dir, "perceive_fixed_obstacle")
    assert s1 > s0
    node = run_page.page.locator(".tn", has_text="perceive_fixed_obstacle")
    node.click()
    _wait_render(run_page)
    assert run_page.slider() == pytest.approx(s0)
    x, y, _ = REF[round(s0 * 10)]
    rx, ry = run_page.robot()
    assert abs(rx - x) <= TOLERANCE and abs(ry - y) <= TOLERANCE
    # at its start the node runs; the wait for the first navigation, ended before, is shown with its outcome
    assert "running" in node.get_attribute("class").split()
    wait = run_page.page.locator(".tn", has_text="wait_navigation(failure)")
    assert "success" in wait.get_attribute("class").split()
    # a step clicked selects its time too
    run_page.page.locator("#steps li", has_text="navigation ended: success").click()
    _wait_render(run_page)
    assert run_page.slider() == pytest.approx(110.2)
    assert "success" in node.get_attribute("class").split()
    assert run_page.errors == []


def test_plans_and_failures_are_shown_from_when_they_happened(run_page, run_dir):
    p = run_page.page
    steps = (run_dir / "steps.txt").read_text().splitlines()
    replan = float(re.match(r"\[\s*([0-9.]+)s\] replan", next(s for s in steps if "] replan " in s)).group(1))
    failed_at = REF_RESULT["failures"][0]["at"]
    assert failed_at < replan

    def shown(selector):
        return [e.get_attribute("visibility") for e in p.locator(selector).all()]

    p.evaluate(f"tacnavView.setTime({failed_at - 1})")
    _wait_render(run_page)
    assert shown("#plans .plan") == ["visible", "hidden"] and shown("#failures .failure") == ["hidden"]
    p.locator("#marks span", has_text="\u2715").click()  # the failure's mark under the slider
    _wait_render(run_page)
    assert run_page.slider() == pytest.approx(failed_at)
    assert shown("#plans .plan") == ["visible", "hidden"] and shown("#failures .failure") == ["visible"]
    p.evaluate(f"tacnavView.setTime({replan})")
    _wait_render(run_page)
    assert shown("#plans .plan") == ["visible", "visible"]
    x, y = (float(v) for v in p.locator("#failures .failure").get_attribute("transform")[10:-1].split(","))
    fx, fy, _ = REF[round(failed_at * 10)]
    assert abs(x - fx) <= TOLERANCE and abs(y - fy) <= TOLERANCE  # where the robot was when it failed
    assert run_page.errors == []


def _hex(colour: str) -> tuple[int, int, int]:
    return tuple(int(colour[i:i + 2], 16) for i in (1, 3, 5))


def take_screenshot(page: Page, t: float, path) -> dict:
    """Select time ``t``, save a screenshot; return where the reference pose lies on it (pixels)."""
    page.page.evaluate(f"tacnavView.setTime({t})")
    _wait_render(page)
    x, y, _ = REF[round(t * 10)]
    # where the world point (x, y) of the reference lies on the screen: the map's own transform
    px, py = page.page.evaluate(
        """([x, y]) => { const g = document.getElementById('world'); const m = g.getScreenCTM();
                         const p = new DOMPoint(x, y).matrixTransform(m); return [p.x, p.y]; }""", [x, y])
    page.page.screenshot(path=str(path))
    return {"robot": (px, py), "pose": (x, y)}


def test_screenshot_shows_the_robot_marker_at_its_recorded_place(run_page, tmp_path):
    from PIL import Image

    from reasoner.run.pictures import NODE_COLOURS, ROBOT_COLOUR

    where = take_screenshot(run_page, 61.3, tmp_path / "run_html.png")
    img = Image.open(tmp_path / "run_html.png").convert("RGB")
    px, py = where["robot"]
    near = [img.getpixel((round(px) + dx, round(py) + dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
    want = _hex(ROBOT_COLOUR)
    assert all(max(abs(a - b) for a, b in zip(c, want)) <= 40 for c in near), near
    # and not elsewhere: the reception, where the robot was at the start, is drawn in its own colour
    sx, sy = run_page.page.evaluate(
        """() => { const m = document.getElementById('world').getScreenCTM();
                   const p = new DOMPoint(2.5, -1.5).matrixTransform(m); return [p.x, p.y]; }""")
    assert max(abs(a - b) for a, b in zip(img.getpixel((round(sx), round(sy))), _hex(NODE_COLOURS["open_space"]))) <= 8


def test_batch_index_sorts_filters_and_links_the_run_pages(browser, tmp_path, run_dir):
    from reasoner.batch.summary import write_index

    rows = []
    for i, (strategy, outcome, reason) in enumerate([
        ("strategies/reactive.pl", "success", ""), ("strategies/plan_execute.pl", "failure",
                                                    "navigation(failure, obstacle(x_wc, west_n1))"),
        ("strategies/reactive.pl", "failure", "no_path(central, printer_room)"),
        ("strategies/plan_execute.pl", "success", ""),
    ], start=1):
        name = Path(strategy).stem
        rows.append({"run_id": f"s-{name}-{i}", "scenario": "s", "strategy": strategy, "seed": i, "outcome": outcome,
                     "reason": reason, "sim_time": 100.0 - i, "distance": 10.0 * i, "replans": 0, "navigations": 1,
                     "failures": []})
    page_dir = tmp_path / "runs" / "s-reactive-1"
    page_dir.mkdir(parents=True)
    shutil.copy(run_dir / "run.html", page_dir / "run.html")
    write_index(tmp_path, rows)
    page = Page(browser, (tmp_path / "index.html").as_uri())
    p = page.page
    runs = lambda: [r.get_attribute("data-run") for r in p.locator("#runs tbody tr").all()]  # noqa: E731
    assert runs() == ["s-plan_execute-2", "s-plan_execute-4", "s-reactive-1", "s-reactive-3"]
    assert "Per strategy" in p.locator("#summary").inner_text()
    p.locator("#runs th", has_text="sim time").click()
    assert runs() == ["s-plan_execute-4", "s-reactive-3", "s-plan_execute-2", "s-reactive-1"]
    p.locator("#runs th", has_text="sim time").click()
    assert runs()[0] == "s-reactive-1"
    p.select_option("#f-outcome", "failure")
    assert sorted(runs()) == ["s-plan_execute-2", "s-reactive-3"]
    p.select_option("#f-reason", "no_path")
    assert runs() == ["s-reactive-3"]
    p.select_option("#f-reason", "")
    p.select_option("#f-outcome", "")
    p.select_option("#f-strategy", "reactive")
    assert sorted(runs()) == ["s-reactive-1", "s-reactive-3"]
    link = p.locator('#runs tr[data-run="s-reactive-1"] a')
    assert link.get_attribute("href") == "runs/s-reactive-1/run.html"
    assert p.locator('#runs tr[data-run="s-reactive-3"] a').count() == 0
    link.click()
    p.wait_for_selector("#robot")
    assert p.locator("#outcome").inner_text() == "success"
    assert page.errors == []
    page.close()


def _spawn_shell(*args, timeout=30):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    child = pexpect.spawn(TACNAV[0], TACNAV[1:] + ["shell", *args], cwd=str(ROOT), encoding="utf-8",
                          timeout=timeout, env=env, dimensions=(40, 200))
    child.expect(r"live view: (http://127\.0\.0\.1:\d+/)")
    url = child.match.group(1)
    child.expect(PROMPT)
    return child, url


def test_live_view_follows_a_shell_navigation(browser):
    child, url = _spawn_shell("--scenario", "scenarios/plain.yaml", "--view")
    page = Page(browser, url)
    p = page.page
    try:
        p.wait_for_function("tacnavView.run.ready && tacnavView.run.traj.length > 0", timeout=10_000)
        start = page.robot()
        assert p.locator("#map rect[data-node]").count() == 18
        before = p.evaluate("tacnavView.run.events")
        child.sendline("query_position(P) then shortest_path(P, printer_room, Path) then start_navigation(Path) "
                       "then wait_navigation(S).")
        child.expect(r"S = success")
        child.expect(PROMPT)
        # the page got the navigation as it went: poses in many events, the steps, the trace nodes
        p.wait_for_function("tacnavView.run.steps.some(s => s[1].startsWith('navigation ended: success'))",
                            timeout=10_000)
        p.wait_for_function("tacnavView.run.nodes.size >= 5 && [...tacnavView.run.nodes.values()]"
                            ".every(n => n.outcome === 'success')", timeout=10_000)
        got = p.evaluate("tacnavView.run.events") - before
        assert got > 20  # a sample every 0.5 s of a navigation of about 35 s
        end = p.evaluate("tacnavView.run.end")
        assert end > 30
        p.evaluate(f"tacnavView.setTime({end})")
        _wait_render(page)
        x, y = page.robot()
        assert (x, y) != start
        assert p.locator("#pose").inner_text().endswith("people") and "in printer_room" in p.locator("#pose").inner_text()
        assert p.locator(".tn", has_text="wait_navigation(success)").count() == 1
        child.sendline("halt.")
        child.expect(pexpect.EOF)
        child.close()
        assert child.exitstatus == 0
        p.wait_for_function("document.getElementById('live-status').textContent.includes('ended')", timeout=10_000)
        with pytest.raises(urllib.error.URLError):
            urllib.request.urlopen(url, timeout=2)  # the server stopped with the session
        assert page.errors == []
    finally:
        page.close()
        if child.isalive():
            child.terminate(force=True)


def test_run_view_streams_the_run_and_changes_nothing_in_it(browser, tmp_path):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(TACNAV + ["run", "scenarios/irst_printer.yaml", "--view", "--view-wait", "60", "--quiet",
                                      "--out", str(tmp_path)], cwd=str(ROOT), env=env, stdout=subprocess.PIPE,
                            text=True)
    try:
        first = proc.stdout.readline()
        url = re.search(r"live view: (http://127\.0\.0\.1:\d+/)", first).group(1)
        page = Page(browser, url)  # the run starts once the page follows it
        page.page.wait_for_function("tacnavView.run.result && tacnavView.run.result.outcome", timeout=60_000)
        assert page.page.locator("#outcome").inner_text() == "success"
        out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 0
        result = json.loads((tmp_path / "result.json").read_text())
        ref = REF_RESULT
        assert {k: v for k, v in result.items() if k not in ("wall_time", "distance")} == \
            {k: v for k, v in ref.items() if k != "distance"}
        n = page.page.evaluate("tacnavView.run.traj.length")
        assert n == len(REF)
        x, y = page.page.evaluate("tacnavView.run.traj[tacnavView.run.traj.length - 1].slice(1, 3)")
        assert abs(x - REF[-1][0]) <= TOLERANCE and abs(y - REF[-1][1]) <= TOLERANCE
        trace_lines = (tmp_path / "trace.txt").read_text().splitlines()
        assert page.page.locator(".tn").count() == len(trace_lines)
        assert page.errors == []
        page.close()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def main(argv) -> int:
    if argv[1:] != ["--screenshot"]:
        print("usage: python tests/test_viewer.py --screenshot", file=sys.stderr)
        return 2
    import tempfile

    from playwright.sync_api import sync_playwright

    from reasoner.run.runner import run_scenario

    with tempfile.TemporaryDirectory() as out, sync_playwright() as pw:
        run_scenario(ROOT / "scenarios" / "irst_printer.yaml", out_dir=out)
        b = pw.chromium.launch(executable_path=chromium_path(), args=["--no-sandbox", "--disable-gpu"])
        page = Page(b, (Path(out) / "run.html").as_uri())
        take_screenshot(page, 61.3, SCREENSHOT)
        b.close()
    print(f"wrote {SCREENSHOT}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
