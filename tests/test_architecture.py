"""The house's rules (docs/architecture.md): who may import whom, no cycles, imports at the top.

Every module of tacnav is read with :mod:`ast` (nothing is imported). The rules:

* an import from one package into another must be allowed by the table of
  ``docs/architecture.md`` (so ``planning`` <- ``navlevel`` <- ``reasoner.run``,
  and the bridge never imports ``run``, ``batch`` or ``cli``);
* no import cycle between packages, nor between modules at load time;
* nothing imports ``reasoner.cli`` but the CLI itself;
* a heavy third-party library is imported only by its owner (the second table);
* in ``reasoner/``, an import inside a function is one of :data:`DEFERRED`;
* a foreign predicate is registered through the bridge (``Engine.register``) only.

Each rule is checked on the real tree, and on a small tree made to break it
(so that the check is seen to fail).
"""

from __future__ import annotations

import ast
import re
import textwrap
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TOP = ("planning", "navlevel", "strategies", "reasoner")

#: The imports that may be made inside a function in reasoner/ (anywhere else: at the top of the module).
#: (importing module prefix, imported module prefix) -> why
DEFERRED = {
    ("reasoner", "distributed"): "optional: pip install 'tacnav[cluster]'",
    ("reasoner", "matplotlib"): "0.26 s of imports, for pictures only",
    ("reasoner", "PIL"): "for the animation and palette pictures only",
    ("reasoner", "reasoner.run.pictures"): "imports matplotlib: only when a run draws its pictures",
    ("reasoner", "rich"): "only for the progress bar on a terminal",
    ("reasoner.run", "navlevel"): "pybullet: only where a simulation starts",
    ("reasoner.run", "reasoner.bridge"): "pyswip starts SWI-Prolog when imported; the batch's fork server "
                                         "preloads reasoner.run.runner and must never hold an engine",
    ("reasoner.batch.worker", "reasoner.bridge"): "the same: the fork server preloads the worker; the run's own "
                                                  "process arms its engine with the run's caps",
    ("reasoner.cli", "planning"): "a sub-command imports what it runs in main(): tacnav --help stays fast",
    ("reasoner.cli", "reasoner"): "the same",
}


@dataclass(frozen=True)
class Import:
    module: str       # the importing module
    target: str       # the imported module (or the package a name is imported from)
    line: int
    inner: bool       # inside a function
    top_level: bool   # run when the module is loaded (not inside a function or class method)


def module_name(root: Path, path: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def source_files(root: Path) -> dict[str, Path]:
    """Every module of tacnav's packages, by dotted name."""
    out = {}
    for top in TOP:
        for path in sorted((root / top).rglob("*.py")):
            if "__pycache__" not in path.parts:
                out[module_name(root, path)] = path
    return out


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _is_main_guard(test) -> bool:
    return (isinstance(test, ast.Compare) and isinstance(test.left, ast.Name) and test.left.id == "__name__"
            and len(test.comparators) == 1 and getattr(test.comparators[0], "value", None) == "__main__")


def imports_of(root: Path) -> list[Import]:
    """Every import statement of every module, resolved to absolute module names."""
    files = source_files(root)
    out = []
    for module, path in files.items():
        tree = ast.parse(path.read_text(), str(path))
        is_package = path.name == "__init__.py"

        def visit(node, inner, top_level):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                    visit(child, True, False)
                    continue
                if isinstance(child, ast.ClassDef):
                    visit(child, inner, top_level)
                    continue
                if isinstance(child, ast.If) and _is_main_guard(child.test):
                    visit(child, inner, False)  # run as a script only, never when imported
                    continue
                if isinstance(child, ast.Import):
                    for alias in child.names:
                        out.append(Import(module, alias.name, child.lineno, inner, top_level))
                elif isinstance(child, ast.ImportFrom):
                    base = _resolve(module, is_package, child)
                    for alias in child.names:
                        sub = f"{base}.{alias.name}"
                        # `from pkg import mod` imports the module pkg.mod; `from mod import name` imports mod
                        out.append(Import(module, sub if sub in files else base, child.lineno, inner, top_level))
                visit(child, inner, top_level)

        visit(tree, False, True)
    return out


def _rules(root: Path, marker: str) -> dict[str, set[str]]:
    """A rules table of docs/architecture.md: first column -> the names in backquotes of the last one."""
    text = (root / "docs" / "architecture.md").read_text()
    m = re.search(rf"<!-- rules: {marker};[^>]*-->\n(.*?)<!-- end of rules -->", text, re.S)
    assert m, f"docs/architecture.md has no rules table for {marker}"
    table = {}
    for row in m.group(1).splitlines()[2:]:
        cells = [c.strip() for c in row.strip().strip("|").split("|")]
        for key in re.findall(r"`([^`]+)`", cells[0]):
            table[key] = set(re.findall(r"`([^`]+)`", cells[-1]))
    return table


def _under(name: str, prefix: str) -> bool:
    return prefix == "" or name == prefix or name.startswith(prefix + ".")


def package_of(module: str, packages) -> str | None:
    """The package of the table a module belongs to (the longest that holds it)."""
    best = None
    for p in packages:
        if _under(module, p) and (best is None or len(p) > len(best)):
            best = p
    return best


def _first_party(name: str) -> bool:
    return name.split(".")[0] in TOP


# -- the rules ---------------------------------------------------------------------------------------------


def layering_violations(root: Path) -> list[str]:
    allowed = _rules(root, "packages")
    bad = []
    for imp in imports_of(root):
        if not _first_party(imp.target):
            continue
        src, dst = package_of(imp.module, allowed), package_of(imp.target, allowed)
        if src is None or dst is None:
            if imp.module != imp.target and not (imp.module == "reasoner" or imp.target == "reasoner"):
                bad.append(f"{imp.module}:{imp.line}: {imp.target}: a module outside the packages of the table")
            continue
        if src != dst and dst not in allowed[src]:
            bad.append(f"{imp.module}:{imp.line}: imports {imp.target}, but {src} may not import {dst} "
                       f"(may: {', '.join(sorted(allowed[src])) or 'nothing of tacnav'})")
    return bad


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the graph (as a list of nodes, first = last), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def walk(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state and (found := walk(m)):
                return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state and (found := walk(n)):
            return found
    return None


def package_cycle(root: Path) -> list[str] | None:
    allowed = _rules(root, "packages")
    graph: dict[str, set[str]] = {}
    for imp in imports_of(root):
        src, dst = package_of(imp.module, allowed), package_of(imp.target, allowed)
        if src and dst and src != dst:
            graph.setdefault(src, set()).add(dst)
    return _cycle(graph)


def module_cycle(root: Path) -> list[str] | None:
    """A cycle of imports run at load time (top-level ones), between modules."""
    files = source_files(root)
    graph: dict[str, set[str]] = {}
    for imp in imports_of(root):
        if imp.top_level and imp.target in files and imp.target != imp.module:
            graph.setdefault(imp.module, set()).add(imp.target)
    return _cycle(graph)


def cli_importers(root: Path) -> list[str]:
    return [f"{imp.module}:{imp.line}: imports {imp.target}" for imp in imports_of(root)
            if _under(imp.target, "reasoner.cli") and not _under(imp.module, "reasoner.cli")]


def owner_violations(root: Path) -> list[str]:
    owners = _rules(root, "dependencies")
    bad = []
    for imp in imports_of(root):
        lib = imp.target.split(".")[0]
        if lib in owners and not any(_under(imp.module, o) for o in owners[lib]):
            bad.append(f"{imp.module}:{imp.line}: imports {lib}, which only {', '.join(sorted(owners[lib]))} may")
    return bad


def hand_registrations(root: Path) -> list[str]:
    """Foreign predicates registered outside the bridge: through libswipl or pyswip, not Engine.register."""
    bad = []
    for module, path in source_files(root).items():
        if _under(module, "reasoner.bridge"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            name = (node.attr if isinstance(node, ast.Attribute) else node.id if isinstance(node, ast.Name)
                    else node.name if isinstance(node, ast.alias)
                    else node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None)
            if name and ("register_foreign" in name or name in ("_register", "_VARARGS", "PL_FA_VARARGS")):
                bad.append(f"{module}:{node.lineno}: {name} (register it with Engine.register)")
    return bad


def inner_import_violations(root: Path, deferred=DEFERRED) -> tuple[list[str], set]:
    """Imports inside functions in reasoner/ that DEFERRED does not allow; and the entries used."""
    bad, used = [], set()
    for imp in imports_of(root):
        if not imp.inner or not _under(imp.module, "reasoner"):
            continue
        keys = [k for k in deferred if _under(imp.module, k[0]) and _under(imp.target, k[1])]
        if keys:
            used.update(keys)
        else:
            bad.append(f"{imp.module}:{imp.line}: imports {imp.target} inside a function "
                       "(move it to the top of the module, or list why in DEFERRED)")
    return bad, used


# -- on the real tree ------------------------------------------------------------------------------------


def test_every_import_between_packages_is_one_the_house_allows():
    assert layering_violations(ROOT) == []


def test_planning_imports_neither_level_and_navlevel_only_planning():
    allowed = _rules(ROOT, "packages")
    assert allowed["planning"] == set() and allowed["navlevel"] == {"planning"}
    reaching_navlevel = {p for p, deps in allowed.items() if "navlevel" in deps} - {"navlevel"}
    assert reaching_navlevel == {"reasoner.run"}


def test_the_bridge_never_imports_run_batch_or_cli():
    assert not _rules(ROOT, "packages")["reasoner.bridge"] & {"reasoner.run", "reasoner.batch", "reasoner.cli"}
    bad = [f"{i.module}:{i.line}: {i.target}" for i in imports_of(ROOT)
           if _under(i.module, "reasoner.bridge")
           and any(_under(i.target, p) for p in ("reasoner.run", "reasoner.batch", "reasoner.cli"))]
    assert bad == []


def test_no_import_cycle_between_packages():
    assert package_cycle(ROOT) is None


def test_no_import_cycle_between_modules_at_load_time():
    assert module_cycle(ROOT) is None


def test_nothing_imports_the_cli_but_its_entry_points():
    assert cli_importers(ROOT) == []
    assert 'tacnav = "reasoner.cli:main"' in (ROOT / "pyproject.toml").read_text()
    assert (ROOT / "reasoner" / "cli" / "__main__.py").is_file()


def test_foreign_predicates_are_registered_through_the_bridge_only():
    assert hand_registrations(ROOT) == []


def test_heavy_libraries_are_imported_by_their_owners_only():
    assert owner_violations(ROOT) == []


def test_imports_inside_functions_are_the_listed_ones():
    bad, used = inner_import_violations(ROOT)
    assert bad == []
    assert set(DEFERRED) - used == set(), "entries of DEFERRED that nothing uses any more: remove them"


def test_the_fork_server_preload_does_not_reach_pyswip_at_load_time():
    files = source_files(ROOT)
    tree = ast.parse(files["reasoner.batch.preload"].read_text())
    preload = next(ast.literal_eval(n.value) for n in tree.body
                   if isinstance(n, ast.Assign) and getattr(n.targets[0], "id", "") == "MODULES")
    top = {}
    for imp in imports_of(ROOT):
        if imp.top_level:
            top.setdefault(imp.module, set()).add(imp.target)
    seen, todo = set(), [m for m in preload if m in files]
    assert "reasoner.run.runner" in todo and "reasoner.batch.worker" in todo
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        for t in top.get(m, ()):
            for mod in (t, *[p for p in files if _under(t, p) and p != t]):  # a module's packages load first
                if mod in files and mod not in seen:
                    todo.append(mod)
    assert "pyswip" not in {t.split(".")[0] for m in seen for t in top.get(m, ())}
    assert not any(_under(m, "reasoner.bridge") for m in seen)


# -- each check, on a tree that breaks its rule ---------------------------------------------------------------


def _tree(tmp_path, files: dict[str, str]) -> Path:
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "architecture.md").write_text((ROOT / "docs" / "architecture.md").read_text())
    for top in TOP:
        (tmp_path / top).mkdir()
        (tmp_path / top / "__init__.py").write_text("")
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        for parent in path.relative_to(tmp_path).parents:
            if parent.parts and not (tmp_path / parent / "__init__.py").exists():
                (tmp_path / parent / "__init__.py").write_text("")
        path.write_text(textwrap.dedent(text))
    return tmp_path


def test_the_checks_see_a_bridge_importing_the_runner_a_cycle_and_the_cli(tmp_path):
    root = _tree(tmp_path, {
        "reasoner/bridge/engine.py": "from reasoner.run import runner\n",
        "reasoner/run/runner.py": "from reasoner.bridge import engine\nfrom reasoner.cli import main\n",
        "planning/map.py": "import navlevel.sim\n",
        "navlevel/sim.py": "",
    })
    bad = layering_violations(root)
    assert any(b.startswith("reasoner.bridge.engine:1: imports reasoner.run.runner, but reasoner.bridge may not")
               for b in bad), bad
    assert any(b.startswith("planning.map:1: imports navlevel.sim, but planning may not import navlevel")
               for b in bad), bad
    assert package_cycle(root) == ["reasoner.bridge", "reasoner.run", "reasoner.bridge"]
    assert module_cycle(root) == ["reasoner.bridge.engine", "reasoner.run.runner", "reasoner.bridge.engine"]
    assert cli_importers(root) == ["reasoner.run.runner:2: imports reasoner.cli"]


def test_the_checks_see_an_unlisted_import_inside_a_function_and_a_library_out_of_place(tmp_path):
    root = _tree(tmp_path, {
        "reasoner/run/scenario.py": """\
            def load():
                import json
                from navlevel import events
                return json, events
            """,
        "reasoner/batch/plan.py": "import pyswip\n",
        "reasoner/run/strategy.py": "from reasoner.bridge.terms import register_foreign\n"
                                    "register_foreign('user', 'clock', 1, print)\n",
    })
    bad, used = inner_import_violations(root)
    assert bad == ["reasoner.run.scenario:2: imports json inside a function "
                   "(move it to the top of the module, or list why in DEFERRED)"]
    assert used == {("reasoner.run", "navlevel")}
    assert owner_violations(root) == ["reasoner.batch.plan:1: imports pyswip, which only reasoner.bridge may"]
    assert hand_registrations(root) == [
        "reasoner.run.strategy:1: register_foreign (register it with Engine.register)",
        "reasoner.run.strategy:2: register_foreign (register it with Engine.register)"]
