# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The dependency rules of docs/design.md, checked on the package's own sources."""

import ast
from pathlib import Path

import pytest

from stewart_ros.core.mechanism import Mechanism
from stewart_ros.core.registry import MECHANISMS

PACKAGE = Path(__file__).resolve().parents[1] / 'stewart_ros'
MECHANISM_FOLDERS = ('hexapod', 'prs3')
ROS_PACKAGES = ('rclpy', 'builtin_interfaces', 'rcl_interfaces', 'std_msgs', 'std_srvs',
                'geometry_msgs', 'sensor_msgs', 'trajectory_msgs', 'diagnostic_msgs',
                'visualization_msgs', 'lifecycle_msgs', 'tf2_ros', 'tf2_msgs')


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix('').parts
    return '.'.join(parts[:-1] if parts[-1] == '__init__' else parts)


MODULES = {module_name(p): p for p in PACKAGE.rglob('*.py')}


def imports(path: Path, *, top_level: bool = True):
    """Yield ``(module, line)`` of each import; top level only, or only inside functions."""
    tree = ast.parse(path.read_text(encoding='utf-8'))
    nodes = tree.body if top_level else [
        n for f in ast.walk(tree) if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
        for n in ast.walk(f)]
    for node in nodes:
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            for alias in node.names:
                sub = f'{node.module}.{alias.name}'
                yield (sub if sub in MODULES else node.module), node.lineno


def where(module: str) -> str:
    """Classify a module: 'shared', a mechanism folder name, 'registry', or 'outside'."""
    parts = module.split('.')
    if parts[:2] != ['stewart_ros', 'core']:
        return 'outside'
    if len(parts) > 2 and parts[2] in MECHANISM_FOLDERS:
        return parts[2]
    if module == 'stewart_ros.core.registry':
        return 'registry'
    return 'shared'


@pytest.mark.parametrize('module', sorted(MODULES))
def test_the_core_never_imports_ros(module):
    if where(module) == 'outside':
        return
    bad = [(m, line) for m, line in imports(MODULES[module])
           if m.split('.')[0] in ROS_PACKAGES]
    assert not bad, f'{module} imports ROS: {bad}'


@pytest.mark.parametrize('module', sorted(MODULES))
def test_each_layer_imports_only_what_the_rules_allow(module):
    kind = where(module)
    for target, line in imports(MODULES[module]):
        if not target.startswith('stewart_ros'):
            continue
        other = where(target)
        if kind == 'shared':
            assert other == 'shared', f'{module}:{line}: the shared layer imports {target}'
        elif kind in MECHANISM_FOLDERS:
            assert other in ('shared', kind), f'{module}:{line}: imports {target}'


def test_only_the_registry_imports_the_adapters():
    # (a benchmark may build the adapter of the mechanism it measures)
    users = {module for module, path in MODULES.items() for target, _ in imports(path)
             if target in {f'stewart_ros.core.{m}.mechanism' for m in MECHANISM_FOLDERS}}
    assert users <= {'stewart_ros.core.registry', 'stewart_ros.benchmarks.fk'}, users


@pytest.mark.parametrize('module', sorted(MODULES))
def test_no_function_level_import_of_the_package(module):
    late = [(m, line) for m, line in imports(MODULES[module], top_level=False)
            if m.startswith('stewart_ros')]
    assert not late, f'{module} imports the package inside functions: {late}'


def test_there_is_no_import_cycle():
    graph = {m: {t for t, _ in imports(p) if t in MODULES and t != m}
             for m, p in MODULES.items()}
    state = {}

    def visit(node, path):
        state[node] = 'open'
        for nxt in graph[node]:
            if state.get(nxt) == 'open':
                pytest.fail('import cycle: ' + ' -> '.join(path[path.index(nxt):] + [nxt]))
            if nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = 'done'
    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


@pytest.mark.parametrize('module', sorted(MODULES))
def test_nothing_outside_a_mechanism_compares_a_mechanism_name(module):
    if where(module) in MECHANISM_FOLDERS + ('registry',):
        return
    names = set(MECHANISMS)
    tree = ast.parse(MODULES[module].read_text(encoding='utf-8'))
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            for side in [node.left] + node.comparators:
                if isinstance(side, ast.Constant) and side.value in names:
                    pytest.fail(f'{module}:{node.lineno}: compares with the mechanism name '
                                f'{side.value!r}')
                # mechanism.name == ..., self.mechanism.name != ...
                if (isinstance(side, ast.Attribute) and side.attr == 'name'
                        and 'mechanism' in ast.unparse(side.value)):
                    pytest.fail(f"{module}:{node.lineno}: compares a mechanism's name")


def test_every_registered_adapter_has_the_whole_interface():
    wanted = [n for n in vars(Mechanism) if not n.startswith('_')] + list(
        Mechanism.__annotations__)
    for name, cls in MECHANISMS.items():
        assert cls.name == name
        missing = [n for n in wanted if not hasattr(cls, n)]
        assert not missing, f'{name}: {missing}'
