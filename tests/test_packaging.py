"""The distribution: a wheel holds every package, the Prolog files and the shipped strategies."""

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_ships_packages_prolog_files_and_strategies(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
                   check=True, capture_output=True)
    (wheel,) = tmp_path.glob("tacnav-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"reasoner/commands/{c.name}" for c in (ROOT / "reasoner" / "commands").glob("*.py")}
    expected |= {f"reasoner/{p.name}" for p in (ROOT / "reasoner").glob("*.pl")}
    expected |= {f"strategies/{p.name}" for p in (ROOT / "strategies").glob("*.pl")}
    expected |= {f"planning/planners/{p.name}" for p in (ROOT / "planning" / "planners").glob("*.py")}
    expected |= {"planning/map.py", "navlevel/sim.py", "reasoner/cli.py"}
    assert expected <= names, sorted(expected - names)
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "tacnav = reasoner.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()
