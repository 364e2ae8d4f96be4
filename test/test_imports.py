"""The package's import graph (read from the source, module-level and deferred imports alike): no cycles, and the
core library imports nothing of ROS, the node, the CLI or the training code."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "olsd_ros"
SHELLS = ("olsd_ros.node", "olsd_ros.cli", "olsd_ros.train", "olsd_ros.bench", "olsd_ros.replay")
"""The thin layers on top: they may import the core; the core may not import them (nor rclpy). A stage's
training task (`<stage>/task.py`, what the Trainer runs) belongs to the training layer."""
ROS = ("rclpy", "rosbag2_py", "sensor_msgs", "std_msgs", "visualization_msgs", "diagnostic_msgs", "std_srvs")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path, known: set[str]) -> set[str]:
    """Absolute names imported anywhere in the file (relative imports resolved; `from pkg import mod` of a known
    module `pkg.mod` is an import of that module only)."""
    name, out = module_name(path), set()
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
            names = {f"{base}.{alias.name}" for alias in node.names}
            submodules = names & known
            out |= submodules if submodules == names else names | {base}  # `from pkg import submodule`
    return out


def graph() -> dict[str, set[str]]:
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    edges = {}
    for name, path in modules.items():
        imported = imports_of(path, set(modules))
        edges[name] = {m for m in imported if m in modules and m != name} | {m for m in imported
                                                                              if m.split(".")[0] in ROS}
    return edges


def in_any(name: str, prefixes: tuple[str, ...]) -> bool:
    return any(name == p or name.startswith(p + ".") for p in prefixes)


def is_shell(name: str) -> bool:
    return in_any(name, SHELLS) or name.endswith(".task")


def find_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    state, stack = {}, []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if m not in edges:
                continue
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state and (found := visit(m)):
                return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(edges):
        if n not in state and (found := visit(n)):
            return found
    return None


def test_the_import_graph_has_no_cycle():
    cycle = find_cycle(graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_core_imports_no_ros_node_cli_or_training_code():
    bad = sorted(f"{n} imports {m}" for n, ms in graph().items() if not is_shell(n) and n != "olsd_ros"
                 for m in ms if is_shell(m) or m.split(".")[0] in ROS)
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_the_checker_sees_a_cycle_and_an_upward_import():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
    assert "olsd_ros.eval.harness" in graph() and "olsd_ros.grid.clean" in graph()["olsd_ros.pipeline"]
