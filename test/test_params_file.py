# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The params-file reader reads every file as rcl does: the same values, the same refusals."""

import math

import pytest
import rclpy
from rclpy.context import Context

from stewart_ros.core.params import ConfigError, load_params_file
from stewart_ros.core.params_file import ParamsFileError, read_params_file, scalar_value
from support.mechanisms import CONFIG_DIR

#: Scalar spellings where YAML 1.1 (PyYAML) and rcl disagree, and the usual ones.
SCALARS = [
    '1', '-1', '+1', '0', '-0', '010', '08', '0x1F', '0X1f', '0x', '1.5', '1.', '.5', '1e5',
    '1E5', '1e-5', '1e+5', '1e', '1e400', '-1e400', '1e-400', '1e-310', '5e-324',
    '2.2250738585072014e-308', 'inf', '-inf', 'Infinity', 'nan', 'NaN', 'nan(1)', '.nan',
    '.NaN', '.inf', '-.inf', '+.INF', '.Inf', '0x1p3', '0x1.8p1', '0x.8', '1_000', '0b1',
    '0o7', 'true', 'True', 'TRUE', 'tRue', 'yes', 'Y', 'y', 'on', 'ON', 'false', 'no', 'N',
    'off', '~', 'null', 'Null', 'abc', '"5"', "'5'", '!!str 5', '!!float 1', '!!int 1.5',
    '9223372036854775807', '9223372036854775808', '-9223372036854775808',
    '-9223372036854775809', '1' * 30, '9' * 5000, '1.7976931348623157e308',
    '1.7976931348623159e308', '00', '007', '0.0', '-0.0', '+.5', '-.5e-3', '1.5.5', '--1',
    '+-1', '0xg', '1e5.5', 'e5', '.', '+', '0e', '"1.0"', '|\n      5',
]


def rcl_overrides(path, node='n', namespace=''):
    """Return the parameter overrides rclpy gives a node started with a params file."""
    context = Context()
    rclpy.init(args=['x', '--ros-args', '--params-file', str(path)], context=context)
    try:
        node = rclpy.create_node(node, namespace=namespace, context=context)
        values = {}
        for name, param in node._parameter_overrides.items():
            value = param.value
            values[name] = list(value) if isinstance(value, (list, tuple)) or hasattr(
                value, 'tolist') else value
        node.destroy_node()
        return values
    finally:
        rclpy.shutdown(context=context)


def same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def test_scalars_are_typed_as_rcl_types_them(tmp_path):
    path = tmp_path / 'scalars.yaml'
    path.write_text('/**:\n  ros__parameters:\n' + ''.join(
        f'    p{i}: {text}\n' for i, text in enumerate(SCALARS)))
    ours = read_params_file(path).sections['/**']
    theirs = rcl_overrides(path)
    wrong = [(text, ours[f'p{i}'], theirs[f'p{i}']) for i, text in enumerate(SCALARS)
             if not same(ours[f'p{i}'], theirs[f'p{i}'])]
    assert wrong == []
    # Where PyYAML would differ: 1e-3 is a float, 1_000 and ~ are text, 010 is octal.
    assert scalar_value('1e-3', None) == 1e-3
    assert scalar_value('1_000', None) == '1_000' and scalar_value('~', None) == '~'
    assert scalar_value('010', None) == 8


def test_sections_namespaces_and_lists_as_rcl_reads_them(tmp_path):
    path = tmp_path / 'sections.yaml'
    path.write_text(
        '/**:\n'
        '  ros__parameters:\n'
        '    a: 1\n'
        '    lists: {floats: [1.0, 2.5], ints: [1, 2], names: [x, "y"], flags: [on, off]}\n'
        '    empty: []\n'
        '    qos_overrides:\n'
        '      /joint_states:\n'
        '        subscription:\n'
        '          reliability: reliable\n'
        '          depth: 7\n'
        'ik_node:\n'
        '  ros__parameters:\n'
        '    a: 2.0\n'
        '    b: text\n'
        'hexapod:\n'
        '  fk_node:\n'
        '    ros__parameters:\n'
        '      c: true\n')
    for node, namespace, section in (('ik_node', '', 'ik_node'),
                                     ('fk_node', 'hexapod', 'hexapod/fk_node'),
                                     ('sim_node', '', 'sim_node')):
        theirs = rcl_overrides(path, node, namespace)
        theirs['empty'] = []            # rcl gives an empty list no type (NOT_SET)
        assert load_params_file(path, section) == theirs
    sections = read_params_file(path).sections
    assert list(sections) == ['/**', 'ik_node', 'hexapod/fk_node']
    assert sections['/**']['qos_overrides./joint_states.subscription.depth'] == 7


@pytest.mark.parametrize('body, fragment', [
    ('    a: [0, 0, 1.0]\n', 'one type'),
    ('    a: &x [1, 2]\n    b: *x\n', 'alias'),
    ('    a:\n    b: 1\n', 'no value'),
    ('    a: [[1, 2], [3, 4]]\n', 'only values'),
    ('    a: "\xff"\n', 'not a YAML text file'),
    ('    a: [1, 2\n', 'not valid YAML'),
], ids=['mixed-list', 'alias', 'empty-value', 'nested-list', 'latin-1', 'syntax'])
def test_files_rcl_refuses_are_refused(tmp_path, body, fragment):
    path = tmp_path / 'bad.yaml'
    path.write_bytes(('/**:\n  ros__parameters:\n' + body).encode('latin-1'))
    with pytest.raises(ParamsFileError, match=fragment):
        read_params_file(path)
    with pytest.raises(Exception, match='parse'):      # rcl's RCLError at init
        rcl_overrides(path)


@pytest.mark.parametrize('data, fragment', [
    (b'foo: 1\n', 'ros__parameters'),
    (b'', 'no ros__parameters'),
    (b'\x00\x01\x02\xff binary', 'not a YAML text file'),
    (b'/**:\n  ros__parameters: 5\n', 'must be a mapping'),
    (b'- 1\n- 2\n', 'before ros__parameters'),
])
def test_files_without_parameters_are_refused(tmp_path, data, fragment):
    path = tmp_path / 'bad.yaml'
    path.write_bytes(data)
    with pytest.raises(ParamsFileError, match=fragment):
        read_params_file(path)
    with pytest.raises(ConfigError, match=fragment):
        load_params_file(path)


def test_a_mapping_inside_a_list_is_refused(tmp_path):
    # rcl reads [{b: 1}] as a parameter "a.b" = [1]; a list of mappings is never meant so.
    path = tmp_path / 'bad.yaml'
    path.write_text('/**:\n  ros__parameters:\n    a: [{b: 1}]\n')
    with pytest.raises(ParamsFileError, match='a list may hold only values, not mappings'):
        read_params_file(path)


def test_utf16_with_a_byte_order_mark_is_read_as_rcl_reads_it(tmp_path):
    text = (CONFIG_DIR / 'hexapod.yaml').read_text(encoding='utf-8')
    path = tmp_path / 'utf16.yaml'
    path.write_bytes(text.encode('utf-16'))
    assert load_params_file(path) == load_params_file(CONFIG_DIR / 'hexapod.yaml')
    assert load_params_file(path) == rcl_overrides(path)


def test_aliases_are_refused_before_any_expansion(tmp_path):
    # A "billion laughs" file: nine levels of nine aliases each (9^9 values if expanded).
    lines = ['/**:', '  ros__parameters:', '    a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]']
    for k in range(1, 10):
        lines.append(f'    a{k}: &a{k} [' + ', '.join([f'*a{k - 1}'] * 9) + ']')
    path = tmp_path / 'bomb.yaml'
    path.write_text('\n'.join(lines) + '\n')
    assert path.stat().st_size < 1500
    with pytest.raises(ParamsFileError, match='line 4: alias \\*a0'):
        read_params_file(path)


def test_deep_nesting_is_refused_without_recursion(tmp_path):
    path = tmp_path / 'deep.yaml'
    path.write_text('/**:\n  ros__parameters:\n    a: ' + '[' * 5000 + ']' * 5000 + '\n')
    with pytest.raises(ParamsFileError, match='only values|nesting depth'):
        read_params_file(path)
    # Nested mappings are dotted names for rcl; libyaml (when PyYAML has it) stops at 1000.
    for depth in (100, 3000):
        path.write_text('/**:\n  ros__parameters:\n    a: ' + '{b: ' * depth + '1'
                        + '}' * depth + '\n')
        try:
            sections = read_params_file(path).sections
        except ParamsFileError as err:
            assert depth > 1000 and 'nesting depth' in str(err)
        else:
            assert sections['/**'] == {'a' + '.b' * depth: 1}


def test_duplicate_keys_keep_the_last_and_are_recorded(tmp_path):
    path = tmp_path / 'twice.yaml'
    path.write_text('/**:\n  ros__parameters:\n    a: 1.0\n    b: 2\n    a: 3.0\n')
    parsed = read_params_file(path)
    assert parsed.sections['/**'] == {'a': 3.0, 'b': 2} == rcl_overrides(path)
    assert parsed.duplicates == [('/**', 'a', 3, 5)]
