# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The documentation against the code: the topic graph, the links, the declared dependencies.

* The README's topic graph (a Mermaid flowchart) names, for every node of the suite, each
  topic it publishes or subscribes and each service it offers, with its message type; the
  nodes built in-process from every shipped params file, in a namespace, have exactly those
  (besides ``/diagnostics`` and TF's ``/tf`` and ``/tf_static``, which the README names in
  its text, and what every rclpy node has), with every name relative to the namespace.
* Every relative link of the README and of ``docs/*.md`` points to a file that exists, and
  a link into a heading (``file.md#heading``) to a heading that exists there.
* ``package.xml`` declares a rosdep key for every package the code imports, and no key it
  does not import; the requirements of ``setup.py`` bring every module the package imports.
"""

import ast
import importlib.metadata
from pathlib import Path
import re
import sys
import xml.etree.ElementTree as ElementTree

import pytest
import rclpy
from rclpy.context import Context

from stewart_ros.bringup import create_nodes, NODES
from stewart_ros.core.params import load_params_file
from support.mechanisms import CONFIG_DIR, ROOT
from support.ros_harness import overrides

README = ROOT / 'README.md'
PAGES = [README] + sorted((ROOT / 'docs').glob('*.md'))
NAMESPACE = 'rig'

# --- the topic graph -----------------------------------------------------------------------

#: ``id["name (qualifier)<br/>package/Type"]`` (a topic) or ``id{{"..."}}`` (a service).
ENDPOINT = re.compile(r'^(\w+)(\["|\{\{")([^"<]+)<br/>(\w+)/(\w+)("\]|"\}\})$')
#: ``id([text])``: something outside the suite (your stack, the drives).
OUTSIDE = re.compile(r'^(\w+)\(\[[^\]]+\]\)$')
ARROW = re.compile(r'\s*-\.?->\s*')
#: A qualifier in a topic's label -> the only mechanism that has the topic.
ONLY_FOR = {'3-PRS': '3prs', 'hexapod': 'stewart'}
#: Absolute topics, named in the README's text: TF's (where tf2_ros can be imported).
TF_TOPICS = {('pub', '/tf', 'tf2_msgs/TFMessage'), ('pub', '/tf_static', 'tf2_msgs/TFMessage')}


def _mermaid(text: str) -> list:
    match = re.search(r'^```mermaid\n(.*?)^```', text, re.S | re.M)
    assert match, 'README.md has no mermaid block'
    return [line.strip() for line in match.group(1).splitlines() if line.strip()]


def documented_graph(text: str) -> dict:
    """
    Read the flowchart: ``{mechanism: {(node, kind, name, type)}}``, kind pub/sub/service.

    Topics qualified ``(3-PRS)`` or ``(hexapod)`` count for that mechanism only.
    """
    lines = _mermaid(text)
    assert lines[0] == 'flowchart LR', lines[0]
    endpoints, outside, nodes, edges = {}, set(), set(), []
    for line in lines[1:]:
        if line.startswith('classDef '):
            continue
        if line.startswith('class '):
            ids, style = line[len('class '):].rsplit(' ', 1)
            assert style == 'ros', line
            nodes |= set(ids.split(','))
        elif (m := ENDPOINT.match(line)):
            ident, opening, label, package, type_name, _ = m.groups()
            name, *rest = label.split(' ', 1)
            qualifiers = re.findall(r'\(([^)]*)\)', rest[0]) if rest else []
            kind = 'service' if opening == '{{"' else 'topic'
            assert (kind == 'service') == ('service' in qualifiers), line
            endpoints[ident] = (kind, name, f'{package}/{type_name}',
                                {ONLY_FOR[q] for q in qualifiers if q in ONLY_FOR})
        elif (m := OUTSIDE.match(line)):
            outside.add(m.group(1))
        else:
            steps = [set(part.split(' & ')) for part in ARROW.split(line)]
            assert len(steps) > 1, f'not understood: {line!r}'
            edges += [(a, b) for here, there in zip(steps, steps[1:]) for a in here
                      for b in there]
    assert nodes == set(NODES), nodes
    for a, b in edges:
        for ident in (a, b):
            assert ident in endpoints or ident in outside or ident in nodes, ident
    graph = {}
    for mechanism in ('stewart', '3prs'):
        entries = set()
        for a, b in edges:
            if a in nodes and b in endpoints and endpoints[b][0] == 'topic':
                node, kind, (_, name, msg, only) = a, 'pub', endpoints[b]
            elif a in endpoints and b in nodes:
                node, (kind, name, msg, only) = b, endpoints[a]
                kind = 'sub' if kind == 'topic' else 'service'
            else:
                continue
            if not only or mechanism in only:
                entries.add((node, kind, name, msg))
        graph[mechanism] = entries
    drawn = {name for _, name, _, _ in endpoints.values()}
    used = {name for entries in graph.values() for _, _, name, _ in entries}
    assert drawn == used, f'drawn but not connected to a node: {drawn - used}'
    return graph


def _type_name(cls) -> str:
    return f'{cls.__module__.split(".")[0]}/{cls.__name__}'


def _entities(node, prefix: str) -> set:
    """``(kind, resolved name, type)`` of every endpoint of a node, ``prefix`` removed."""
    out = {('pub', p.topic_name, _type_name(p.msg_type)) for p in node.publishers}
    out |= {('sub', s.topic_name, _type_name(s.msg_type)) for s in node.subscriptions}
    out |= {('service', node.resolve_service_name(s.srv_name).replace(prefix, '/'),
             _type_name(s.srv_type)) for s in node.services}
    return out


def actual_graph(config) -> set:
    """Build every node from a params file in a namespace; return what each one has."""
    context = Context()
    rclpy.init(context=context)
    nodes = []
    try:
        plain = rclpy.create_node('plain', namespace=NAMESPACE, context=context)
        nodes.append(plain)
        # What every rclpy node has: /rosout, /parameter_events, the parameter services.
        common = _entities(plain, f'/{NAMESPACE}/plain/')
        nodes += create_nodes(list(NODES), context=context, namespace=NAMESPACE,
                              parameter_overrides=overrides(config))
        found = set()
        for node in nodes[1:]:
            entities = _entities(node, f'/{NAMESPACE}/{node.get_name()}/') - common
            diagnostics = ('pub', '/diagnostics', 'diagnostic_msgs/DiagnosticArray')
            assert diagnostics in entities, node.get_name()
            for kind, name, msg in entities - {diagnostics} - TF_TOPICS:
                assert name.startswith(f'/{NAMESPACE}/'), (node.get_name(), name)
                found.add((node.get_name(), kind, name[len(NAMESPACE) + 2:], msg))
        return found
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.shutdown(context=context)


@pytest.mark.parametrize('config', sorted(CONFIG_DIR.glob('*.yaml')), ids=lambda p: p.name)
def test_the_topic_graph_is_what_the_nodes_have(config):
    documented = documented_graph(README.read_text(encoding='utf-8'))
    mechanism = load_params_file(config).get('mechanism', 'stewart')
    actual = actual_graph(config)
    assert actual == documented[mechanism], (
        f'in the nodes, not in the README: {sorted(actual - documented[mechanism])}; '
        f'in the README, not in the nodes: {sorted(documented[mechanism] - actual)}')


def test_the_graph_reader_sees_what_is_drawn():
    text = '\n'.join(['```mermaid', 'flowchart LR', '    you([your stack])',
                      '    a["a (3-PRS)<br/>std_msgs/String"]', '    b["b<br/>std_msgs/Empty"]',
                      '    s{{"s (service)<br/>std_srvs/Trigger"}}',
                      '    you --> a --> ik_node & fk_node', '    fk_node --> b',
                      '    you -.-> s -.-> sim_node',
                      '    class ik_node,fk_node,sim_node,dynamics_node,marker_node ros', '```'])
    graph = documented_graph(text)
    assert graph['stewart'] == {('fk_node', 'pub', 'b', 'std_msgs/Empty'),
                                ('sim_node', 'service', 's', 'std_srvs/Trigger')}
    assert graph['3prs'] == graph['stewart'] | {('ik_node', 'sub', 'a', 'std_msgs/String'),
                                                ('fk_node', 'sub', 'a', 'std_msgs/String')}
    with pytest.raises(AssertionError, match='not connected'):
        documented_graph(text.replace('    fk_node --> b\n', ''))


# --- links ---------------------------------------------------------------------------------

LINK = re.compile(r'\[[^\]]*\]\(([^)\s]+)\)')
FENCE = re.compile(r'^```.*?^```', re.S | re.M)


def _prose(path: Path) -> str:
    """Return the text of a Markdown file without its fenced code blocks."""
    return FENCE.sub('', path.read_text(encoding='utf-8'))


def anchors(path: Path) -> set:
    """Return the ids GitHub gives the headings of a Markdown file."""
    out, seen = set(), {}
    for heading in re.findall(r'^#{1,6} (.+)$', _prose(path), re.M):
        slug = re.sub(r'[^\w\- ]', '', heading.strip().lower()).replace(' ', '-')
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        out.add(slug if count == 0 else f'{slug}-{count}')
    return out


def relative_links(path: Path) -> list:
    """``(target file, fragment)`` of every link of a page that is not a URL."""
    out = []
    for target in LINK.findall(_prose(path)):
        if re.match(r'[a-z][a-z0-9+.-]*:', target):
            continue
        file_part, _, fragment = target.partition('#')
        out.append(((path.parent / file_part).resolve() if file_part else path, fragment))
    return out


def test_the_pages_link_to_each_other():
    linked = {target for page in PAGES for target, _ in relative_links(page)}
    assert set(PAGES) - {README} <= linked, 'a page of docs/ that nothing links to'


@pytest.mark.parametrize('page', PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_relative_link_points_to_an_existing_file(page):
    for target, fragment in relative_links(page):
        assert target.exists(), f'{page.name}: {target.relative_to(ROOT)} does not exist'
        if fragment and target.suffix == '.md':
            assert fragment in anchors(target), f'{page.name}: no #{fragment} in {target.name}'


def test_the_anchor_rule_is_githubs(tmp_path):
    page = tmp_path / 'page.md'
    page.write_text('# `ik_node` — target pose → actuator commands\n## Notes\n## Notes\n'
                    '```\n# not a heading\n```\n## The 3-PRS mechanism (Li & Xu 2005)\n')
    assert anchors(page) == {'ik_node--target-pose--actuator-commands', 'notes', 'notes-1',
                             'the-3-prs-mechanism-li--xu-2005'}


# --- dependencies --------------------------------------------------------------------------

#: Import name -> rosdep key (for a ROS package the key is its name).
ROSDEP_KEYS = {
    'ament_flake8': 'ament_flake8', 'ament_index_python': 'ament_index_python',
    'ament_pep257': 'ament_pep257', 'builtin_interfaces': 'builtin_interfaces',
    'diagnostic_msgs': 'diagnostic_msgs', 'geometry_msgs': 'geometry_msgs',
    'launch': 'launch', 'launch_ros': 'launch_ros', 'lifecycle_msgs': 'lifecycle_msgs',
    'rcl_interfaces': 'rcl_interfaces',
    'rclpy': 'rclpy', 'rosgraph_msgs': 'rosgraph_msgs', 'sensor_msgs': 'sensor_msgs',
    'std_msgs': 'std_msgs', 'std_srvs': 'std_srvs', 'tf2_ros': 'tf2_ros',
    'trajectory_msgs': 'trajectory_msgs',
    'visualization_msgs': 'visualization_msgs',
    'hypothesis': 'python3-hypothesis', 'matplotlib': 'python3-matplotlib',
    'numpy': 'python3-numpy', 'pytest': 'python3-pytest', 'scipy': 'python3-scipy',
    'tqdm': 'python3-tqdm', 'yaml': 'python3-yaml',
    # The Python module of the pip package; the key names the ROS release of the library.
    'ruckig': 'ruckig',
}

#: Modules imported optionally (``try: import ...`` with a fallback), and why setup.py
#: cannot bring them.
OPTIONAL_MODULES = {'tf2_ros': 'a ROS installation has it; the ROS 2 Jazzy wheels on PyPI '
                               'do not'}


def imported_modules(*folders) -> set:
    """Return the top-level names of the modules the files under ``folders`` import."""
    out = set()
    for folder in folders:
        for path in (ROOT / folder).rglob('*.py'):
            for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
                if isinstance(node, ast.Import):
                    out |= {alias.name.split('.')[0] for alias in node.names}
                elif isinstance(node, ast.ImportFrom) and node.level == 0:
                    out.add(node.module.split('.')[0])
    own = {'stewart_ros', 'support'} | {p.stem for p in (ROOT / 'test').glob('test_*.py')}
    return {m for m in out if m not in sys.stdlib_module_names and m not in own}


def _keys(modules) -> set:
    unknown = sorted(set(modules) - set(ROSDEP_KEYS))
    assert not unknown, f'imported, without a rosdep key in ROSDEP_KEYS: {unknown}'
    return {ROSDEP_KEYS[m] for m in modules}


def _declared(*tags) -> set:
    root = ElementTree.parse(ROOT / 'package.xml').getroot()
    return {e.text.strip() for tag in tags for e in root.iter(tag)}


def test_package_xml_declares_what_the_code_imports():
    runtime = _keys(imported_modules('stewart_ros', 'launch', 'examples'))
    assert _declared('depend', 'exec_depend') == runtime
    tests = _keys(imported_modules('test')) - runtime
    assert _declared('test_depend') == tests


def _setup_requirements() -> list:
    """Return the requirements of setup.py: install_requires and every extra."""
    tree = ast.parse((ROOT / 'setup.py').read_text(encoding='utf-8'))
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call)
                and getattr(n.func, 'id', None) == 'setup')
    keywords = {k.arg: ast.literal_eval(k.value) for k in call.keywords
                if k.arg in ('install_requires', 'extras_require')}
    return keywords['install_requires'] + [r for extra in keywords['extras_require'].values()
                                           for r in extra]


def _data_files() -> dict:
    """Return the ``data_files`` of setup.py, globs expanded here: ``{folder: [file]}``."""
    tree = ast.parse((ROOT / 'setup.py').read_text(encoding='utf-8'))
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call)
                and getattr(n.func, 'id', None) == 'setup')
    expression = next(k.value for k in call.keywords if k.arg == 'data_files')

    def in_root(pattern):
        return [p.relative_to(ROOT).as_posix() for p in ROOT.glob(pattern)]
    pairs = eval(compile(ast.Expression(expression), 'setup.py', 'eval'),  # noqa: S307
                 {'__builtins__': {}, 'glob': in_root, 'sorted': sorted,
                  'PACKAGE': 'stewart_ros'})
    return {folder: list(files) for folder, files in pairs}


def test_setup_py_installs_every_example_and_config():
    installed = _data_files()
    for folder, pattern in (('examples', '*'), ('config', '*.yaml'),
                            ('launch', '*.launch.py')):
        files = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / folder).glob(pattern)
                       if p.is_file())
        assert files, folder
        assert sorted(installed[f'share/stewart_ros/{folder}']) == files, folder


def _name(requirement: str) -> str:
    return re.split(r'[\s\[<>=!~;]', requirement, 1)[0].lower().replace('_', '-')


def _closure(requirements) -> set:
    """Return every installed distribution the requirements bring, dependencies included."""
    todo, seen = [_name(r) for r in requirements], set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        try:
            todo += [_name(r) for r in importlib.metadata.requires(name) or []
                     if 'extra ==' not in r]
        except importlib.metadata.PackageNotFoundError:
            pass
    return seen


def _providers(module: str) -> set:
    names = importlib.metadata.packages_distributions().get(module)
    if not names:           # a compiled module alone (ruckig.cpython-*.so)
        names = [d.metadata['Name'] for d in importlib.metadata.distributions()
                 if any(f.parts[0].split('.')[0] == module for f in d.files or ())]
    return {n.lower().replace('_', '-') for n in names}


def _guarded_imports(tree) -> set:
    """Return the import statements inside a ``try`` that catches ImportError."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Try) and any(
                isinstance(h.type, ast.Name) and h.type.id in ('ImportError',
                                                               'ModuleNotFoundError')
                for h in node.handlers):
            out |= {id(n) for statement in node.body for n in ast.walk(statement)}
    return out


def test_optional_modules_are_imported_with_a_fallback():
    found = set()
    for path in (ROOT / 'stewart_ros').rglob('*.py'):
        tree = ast.parse(path.read_text(encoding='utf-8'))
        guarded = _guarded_imports(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            else:
                continue
            for name in names:
                if name.split('.')[0] in OPTIONAL_MODULES:
                    found.add(name.split('.')[0])
                    assert id(node) in guarded, (f'{path.relative_to(ROOT)}:{node.lineno}: '
                                                 f'{name} imported without a fallback')
    assert found == set(OPTIONAL_MODULES)


def test_setup_py_requirements_bring_every_imported_module():
    # The launch file runs only in a ROS installation (launch is not on PyPI): not here.
    brought = _closure(_setup_requirements())
    for module in sorted(imported_modules('stewart_ros', 'examples', 'test')
                         - set(OPTIONAL_MODULES)):
        providers = _providers(module)
        assert providers, f'{module}: not installed'
        assert providers & brought, f'{module} ({providers}): not required by setup.py'
