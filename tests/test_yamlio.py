"""The one-pass reader of plain YAML data gives exactly what the careful path gives.

``planning.yamlio.load_text`` first builds a document straight from the parser's events
when it is plain data (mappings, lists, untagged scalars, no anchors, aliases, tags or merge
keys); anything else, errors included, goes the careful way (limits checked on the events,
then PyYAML's constructors). Both must give the same objects: values and their types
(``1``, ``1.0``, ``True`` are equal in Python, not the same), the mappings' lines, keys' lines
and keys written twice.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from planning import yamlio
from planning.errors import MapFormatError
from planning.generate import building_yaml

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(p for p in ROOT.glob("**/*.yaml") if ".venv" not in p.parts and "runs" not in p.parts)
SCALARS = [
    "1", "-2", "+3", "0x1f", "0o17", "0b101", "1_000", "00012", "190:20:30", "1.5", "1e3", "-2.5E-1", "1.0e+3",
    ".5", "0.", ".inf", "-.Inf", ".nan", "true", "False", "yes", "no", "on", "off", "null", "~", "", "'q'", '"d"',
    '"1"', "x y", "a", "2001-12-14", "2001-12-14t21:59:43.10-05:00", "=", "<<",
]


def careful(text: str):
    """The careful path alone: the limits checked on the events, then PyYAML's construction."""

    def fail(message, line=None):
        raise MapFormatError(f"{line}: {message}")

    yamlio._check_limits(text, fail)
    loader = yamlio.SafeYamlLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def described(value):
    """Everything a reader of the document may look at, types and lines included."""
    if isinstance(value, dict):
        return (
            "map", getattr(value, "line", None), dict(getattr(value, "key_lines", {})),
            list(getattr(value, "duplicates", [])),
            [(type(k).__name__, k, described(v)) for k, v in value.items()],
        )
    if isinstance(value, list):
        return ("list", [described(v) for v in value])
    return (type(value).__name__, "nan" if value != value else value)


def fuzz(rng: random.Random, depth: int = 0) -> str:
    r = rng.random()
    if depth > 3 or r < 0.4:
        return rng.choice(SCALARS)
    if r < 0.7:
        items = [f"{rng.choice(SCALARS) or 'k'}: {fuzz(rng, depth + 1)}" for _ in range(rng.randint(0, 4))]
        return "{" + ", ".join(items) + "}"
    return "[" + ", ".join(fuzz(rng, depth + 1) for _ in range(rng.randint(0, 4))) + "]"


def documents():
    yield from ((p.relative_to(ROOT).as_posix(), p.read_text(encoding="utf-8")) for p in SHIPPED)
    yield "building 300", building_yaml(300, seed=2)
    yield "block style", "a:\n  b: 1\n  c:\n    - x\n    - 2.5\n  b: 3\nd: [1, {e: 1e3}]\n"
    rng = random.Random(13)
    for i in range(400):
        lines = [f"k{rng.randint(0, 4)}: {fuzz(rng)}" for _ in range(rng.randint(1, 6))]
        yield f"fuzz {i}", "\n".join(lines) + "\n"


def test_the_one_pass_reader_builds_what_the_careful_path_builds():
    plain = 0
    for name, text in documents():
        try:
            got = yamlio._plain_data(text)
        except yamlio._Unusual:
            continue
        plain += 1
        assert described(got) == described(careful(text)), name
    assert plain >= len(SHIPPED) + 100  # every shipped file, and many of the fuzzed ones, are plain data


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_shipped_file_is_read_in_one_pass(path):
    yamlio._plain_data(path.read_text(encoding="utf-8"))  # raises _Unusual otherwise


@pytest.mark.parametrize(
    "text",
    [
        "a: &x [1, 2]\nb: *x\n",  # anchors and aliases
        "a: !!str 1\n",  # a tag
        "base: &b {x: 1}\nc: {<<: *b, y: 2}\n",  # a merge key
        "? [1, 2]\n: x\n",  # a list as a key
        "a: 2001-12-14\n",  # a timestamp
        "a: 1\n---\nb: 2\n",  # two documents
        "a: [1, 2\n",  # a syntax error
        "a: " + "[" * (yamlio.MAX_DEPTH + 1) + "]" * (yamlio.MAX_DEPTH + 1) + "\n",  # too deep
        "",  # no document
    ],
    ids=["alias", "tag", "merge", "list key", "timestamp", "two documents", "syntax", "deep", "empty"],
)
def test_what_is_not_plain_data_goes_the_careful_way(text):
    with pytest.raises(yamlio._Unusual):
        yamlio._plain_data(text)
    try:
        want = described(careful(text))
    except Exception:  # the careful path refuses it: load_text says why, in one line
        with pytest.raises(MapFormatError, match=r"^f\.yaml:\d+: "):
            yamlio.load_text(text, "f.yaml", duplicates="keep")
    else:
        assert described(yamlio.load_text(text, "f.yaml", duplicates="keep")) == want
