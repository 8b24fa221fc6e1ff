# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The ``stewart`` command: JSON output, exit codes, config checks, docs in step."""

import json

import numpy as np
from numpy.testing import assert_allclose
import pytest

from stewart_ros.cli import main
from stewart_ros.cli.params import parameter_block
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.params import geometry_from_file
from support.mechanisms import CONFIG_DIR, DATA_DIR, ROOT

HEXAPOD = str(CONFIG_DIR / 'hexapod.yaml')


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_ik_json_reachable(capsys):
    code, out, _ = run(capsys, 'ik', '--config', HEXAPOD, '--pose', '0.01', '0', '0.56', '0',
                       '0', '0', '1', '--twist', '0', '0', '0.1', '0', '0', '0')
    assert code == 0
    data = json.loads(out)
    geometry = geometry_from_file(HEXAPOD)
    expected = ik.leg_lengths(geometry, np.array([0.01, 0.0, 0.56]), np.eye(3))
    assert_allclose(data['lengths'], expected, atol=1e-12)
    assert data['within_limits'] is True and data['violations'] == []
    assert_allclose(data['leg_rates'], ik.jacobian(geometry, np.array([0.01, 0, 0.56]),
                                                   np.eye(3))[:, 2] * 0.1, atol=1e-12)
    assert data['jacobian_condition_number'] > 1.0


def test_ik_json_unreachable_names_legs(capsys):
    code, out, _ = run(capsys, 'ik', '--config', HEXAPOD, '--pose', '0', '0', '0.8', '0', '0',
                       '0', '1')
    assert code == 1
    data = json.loads(out)
    assert data['within_limits'] is False
    assert {v['leg'] for v in data['violations']} == set(data['leg_names'])
    assert {v['limit'] for v in data['violations']} == {'max_length'}


def test_ik_bad_input(capsys):
    code, _, err = run(capsys, 'ik', '--config', HEXAPOD, '--pose', '0', '0', '0.5', '0', '0',
                       '0', '0')
    assert code == 2 and 'quaternion norm' in err
    code, _, err = run(capsys, 'ik', '--config', str(DATA_DIR / 'broken.yaml'), '--pose',
                       '0', '0', '0.5', '0', '0', '0', '1')
    assert code == 2 and 'leg_max_length' in err


def test_check_config(capsys, tmp_path):
    code, out, _ = run(capsys, 'check-config', str(CONFIG_DIR / 'geng1992_example.yaml'))
    assert code == 0 and '6-3 class' in out
    code, out, _ = run(capsys, 'check-config', str(DATA_DIR / 'broken.yaml'))
    assert code == 2 and 'error: leg_max_length: leg leg_3' in out
    bad = tmp_path / 'typo.yaml'
    text = (CONFIG_DIR / 'hexapod.yaml').read_text()
    bad.write_text(text.replace('leg_max_length:', 'leg_max_lenght:').replace(
        'base_joint_max_angle: 0.6981317', 'base_joint_max_angle: 1'))
    code, out, _ = run(capsys, 'check-config', str(bad))
    assert code == 2
    assert 'leg_max_lenght: unknown parameter (did you mean leg_max_length?)' in out
    # Every problem at once: the unknown key and the parameter it was meant to be.
    assert 'error: leg_max_length: required parameter is missing' in out
    # An integer where a float is required is the float it means (nodes and CLI alike).
    assert 'base_joint_max_angle' not in out


@pytest.mark.parametrize('path', sorted(CONFIG_DIR.glob('*.yaml')), ids=lambda p: p.name)
def test_every_shipped_config_checks_clean(capsys, path):
    code, out, _ = run(capsys, 'check-config', str(path))
    assert code == 0, out
    assert 'warning' not in out


def test_the_parameter_reference_is_current():
    text = (ROOT / 'docs' / 'parameters.md').read_text(encoding='utf-8')
    assert parameter_block() in text, 'run: stewart params --write docs/parameters.md'


def test_the_parameter_reference_prints_every_list_default_as_it_is():
    """Each list default in docs/parameters.md reads back as the spec's default."""
    import ast
    import re
    from stewart_ros.cli.params import reference
    from stewart_ros.core.registry import MECHANISMS
    from stewart_ros.nodes.specs import node_parameter_modules, SUITE_PARAMETERS
    specs = [s for m in MECHANISMS.values() for s in m.parameters] + list(SUITE_PARAMETERS)
    specs += [s for module in node_parameter_modules().values() for s in module.PARAMETERS]
    rows = {}
    for line in reference().splitlines():
        cells = [c.strip() for c in line.split(' | ')]
        if line.startswith('| `'):
            rows.setdefault(cells[0].strip('|` '), []).append(cells[2])

    def read(text):
        text = re.sub(r'\binf\b', '1e999', text)             # literal_eval reads no inf
        repeated = re.fullmatch(r'(\[.*\]) x (\d+)', text)
        return (ast.literal_eval(repeated[1]) * int(repeated[2]) if repeated
                else ast.literal_eval(text))

    checked = 0
    for spec in specs:
        if not isinstance(spec.default, list) or spec.kind == 'string_array':
            continue
        # one name may head rows of several tables (the mechanisms' own defaults)
        defaults = [s.default for s in specs if s.name == spec.name]
        printed = [read(text) for text in rows[spec.name]]
        assert spec.default in printed, (spec.name, rows[spec.name])
        assert all(value in defaults for value in printed), (spec.name, rows[spec.name])
        checked += 1
    assert checked >= 8


@pytest.mark.parametrize('flag', ['--write', '--readme'])
def test_params_write_rewrites_only_the_block(capsys, tmp_path, flag):
    # --readme is the flag's earlier name, kept for scripts that use it.
    path = tmp_path / 'reference.md'
    path.write_text('# Title\n\n<!-- params:begin -->\nold\n<!-- params:end -->\n\nafter\n',
                    encoding='utf-8')
    code, out, err = run(capsys, 'params', flag, str(path))
    assert code == 0 and out == '' and err == ''
    assert path.read_text(encoding='utf-8') == f'# Title\n\n{parameter_block()}\n\nafter\n'
    code, out, _ = run(capsys, 'params')
    assert code == 0 and out.strip() in parameter_block()
