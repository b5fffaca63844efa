"""Write one benchmark's section of BENCHMARKS.md, leaving the other sections alone.

Each bench script owns the text between ``<!-- bench:NAME -->`` and
``<!-- /bench:NAME -->``; sections are kept in name order.
"""

from __future__ import annotations

import os
import platform
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BENCHMARKS = ROOT / "BENCHMARKS.md"
HEADER = (
    "# Benchmarks\n\n"
    "Written by `make bench` (each `bench/*.py` rewrites its own section). "
    "These machines are shared and noisy: read the ratios and medians, measured in one run "
    "against the named baseline, not single timings.\n"
)


def machine() -> str:
    """One line describing the machine the figures were taken on."""
    try:
        cpu = next(
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        )
    except (OSError, StopIteration):
        cpu = platform.processor() or "unknown cpu"
    try:
        swipl = subprocess.run(["swipl", "--version"], capture_output=True, text=True).stdout.strip()
    except OSError:
        swipl = "no swipl"
    return (
        f"{platform.node()}: {os.cpu_count()} cores, {cpu}; Python {platform.python_version()}, "
        f"{swipl}; {time.strftime('%Y-%m-%d')}"
    )


def median_time(fn, repeat: int = 7, number: int = 1) -> float:
    """The median wall time of ``number`` calls of ``fn``, over ``repeat`` rounds (seconds per call)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def record(name: str, body: str) -> None:
    """Replace (or add) the section ``name`` of BENCHMARKS.md with ``body``."""
    text = BENCHMARKS.read_text() if BENCHMARKS.exists() else HEADER
    command = f"{Path(sys.executable).name} bench/{name}.py"
    block = (
        f"<!-- bench:{name} -->\n## {name}\n\n`{command}` (or `make bench`), on {machine()}.\n\n"
        f"{body.strip()}\n<!-- /bench:{name} -->"
    )
    pattern = re.compile(rf"<!-- bench:{re.escape(name)} -->.*?<!-- /bench:{re.escape(name)} -->", re.S)
    sections = dict(
        (m.group(1), m.group(0))
        for m in re.finditer(r"<!-- bench:(\w+) -->.*?<!-- /bench:\1 -->", text, re.S)
    )
    sections[name] = block
    head = pattern.sub("", text).split("<!-- bench:")[0].rstrip() + "\n\n"
    BENCHMARKS.write_text(head + "\n\n".join(sections[k] for k in sorted(sections)) + "\n")
