"""A strategy written from docs/strategies.md alone runs the paper's scenarios."""

from pathlib import Path

import pytest

from reasoner.run.runner import run_scenario

ROOT = Path(__file__).resolve().parent.parent
STRATEGY = ROOT / "tests" / "data" / "strategies" / "from_docs.pl"
SCENARIOS = ROOT / "scenarios"


@pytest.mark.parametrize(
    "name, final_node",
    [("irst_printer", "printer_room"), ("landmark_miss", "office_c1")],
)
def test_from_docs_strategy_succeeds(tmp_path, name, final_node):
    result = run_scenario(
        SCENARIOS / f"{name}.yaml",
        strategy=str(STRATEGY),
        out_dir=tmp_path / name,
        pictures=False,
    )
    assert result["outcome"] == "success", result
    assert result["final_node"] == final_node
    assert result["failures"], "the scenario should have made a navigation fail"
    if name == "irst_printer":
        # It went round the fixed obstacle on x_wc-west_n1, by the central corridor.
        assert "central" in result["history"]
