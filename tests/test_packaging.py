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
    expected = {p.relative_to(ROOT).as_posix() for pkg in ("reasoner", "planning", "navlevel", "strategies")
                for p in (ROOT / pkg).rglob("*") if p.suffix in (".py", ".pl") and "__pycache__" not in p.parts}
    assert {"reasoner/prolog/tactics.pl", "reasoner/cli/__init__.py", "reasoner/cli/__main__.py",
            "strategies/reactive.pl", "planning/map.py", "planning/planners/__init__.py", "navlevel/sim.py"} <= expected
    assert expected <= names, sorted(expected - names)
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "tacnav = reasoner.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()
