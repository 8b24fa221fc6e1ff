# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The ``stewart`` command on hostile input: each class found by fuzzing says why, exit 2."""

import json
import os
from pathlib import Path
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from stewart_ros.cli import CLOSED_PIPE, main
import stewart_ros.cli.dynamics as dynamics_command
from stewart_ros.core import input_files
from stewart_ros.core.trajectory_csv import TrajectoryTable
from stewart_ros.demo import main as demo
from support.mechanisms import CONFIG_DIR, ROOT

HEXAPOD = CONFIG_DIR / 'hexapod.yaml'
GENG = CONFIG_DIR / 'geng1992_example.yaml'
PAPER = ['0.313048', '0.362831', '0.339809', '0.455407', '0.474476', '0.315523']
TRAJECTORY_HEADER = 't,px,py,pz,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz'


def stewart(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def hexapod_text() -> str:
    return HEXAPOD.read_text(encoding='utf-8')


@pytest.mark.parametrize('name, data, fragment', [
    ('latin-1', hexapod_text().replace('base_frame: base', 'base_frame: b\xe4se')
     .encode('latin-1'), 'not a YAML text file'),
    ('utf-16-no-bom', hexapod_text().encode('utf-16-le'), 'not a YAML text file'),
    ('binary', bytes(range(256)) * 8, 'not a YAML text file'),
    ('nested-lists', ('/**:\n  ros__parameters:\n    home_pose: ' + '[' * 1200
                      + ']' * 1200 + '\n').encode(), 'line 3: '),
    ('alias-bomb', ('/**:\n  ros__parameters:\n    a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1]\n'
                    + ''.join(f'    b{k}: &b{k} [' + ', '.join(
                        [f'*{"a" if k == 0 else f"b{k - 1}"}'] * 9) + ']\n'
                        for k in range(9))).encode(), 'aliases are not supported'),
    ('empty', b'', 'no ros__parameters'),
    ('not-a-mapping', b'- 1\n- 2\n', 'before ros__parameters'),
])
def test_check_config_refuses_files_it_cannot_read(tmp_path, capsys, name, data, fragment):
    path = tmp_path / f'{name}.yaml'
    path.write_bytes(data)
    code, out, err = stewart(capsys, 'check-config', path)
    assert code == 2 and fragment in out + err
    assert len((out + err).strip().splitlines()) == 1


@pytest.mark.parametrize('line, fragment', [
    ('    platform_mass: ' + '9' * 5000,
     'platform_mass: expected a float, got a string'),
    ('    1: 2', '1: unknown parameter'),
    ('    true: 3', 'true: unknown parameter'),
    ('    null: 4', 'null: unknown parameter'),
    ('    null:', 'null: no value'),
    ('    platform_mass: 1e400', 'platform_mass: expected a float, got a string'),
    ('    home_pose: [0, 0, 0.55, 0, 0, 0, 1]', 'home_pose: a list must hold values of one '
     'type, got float and integer (write 1.0, not 1)'),
])
def test_check_config_names_the_value_and_line(tmp_path, capsys, line, fragment):
    path = tmp_path / 'odd.yaml'
    path.write_text(hexapod_text() + line + '\n')
    code, out, err = stewart(capsys, 'check-config', path)
    assert code == 2 and fragment in out + err


def test_check_config_reports_a_missing_home_pose_with_the_type_errors(tmp_path, capsys):
    text = hexapod_text().replace('    home_pose: [0.0, 0.0, 0.55, 0.0, 0.0, 0.0, 1.0]\n', '')
    text = text.replace('platform_mass: 10.0', "platform_mass: 'ten'").replace(
        'platform_frame: platform', 'platform_frame: 7')
    path = tmp_path / 'many.yaml'
    path.write_text(text)
    code, out, _ = stewart(capsys, 'check-config', path)
    assert code == 2
    errors = [line for line in out.splitlines() if line.startswith('error: ')]
    assert "error: platform_mass: expected a float, got a string 'ten' (line 32)" in errors
    assert 'error: platform_frame: expected a string, got an integer 7 (line 8)' in errors
    assert 'error: home_pose: required parameter is missing' in errors
    assert len(errors) == 3
    assert 'note: the geometry and the node settings that depend on it were not checked' in out


def test_check_config_runs_the_dynamics_node_checks(tmp_path, capsys):
    path = tmp_path / 'cylinder.yaml'
    path.write_text(hexapod_text().replace('leg_cylinder_length: [0.45,',
                                           'leg_cylinder_length: [0.95,'))
    code, out, _ = stewart(capsys, 'check-config', path)
    assert code == 2
    assert ('error: dynamics_node: leg_cylinder_length: leg_1: cylinder of 0.95 m is longer '
            'than the minimum leg length 0.5 m') in out
    path.write_text(hexapod_text().replace('leg_rod_length: [0.35, 0.35, 0.35, 0.35, 0.35, '
                                           '0.35]', 'leg_rod_length: [0.2, 0.2, 0.2, 0.2, '
                                           '0.2, 0.2]'))
    code, out, _ = stewart(capsys, 'check-config', path)
    assert code == 2 and 'cylinder 0.45 m + rod 0.2 m is shorter than the maximum leg' in out


def test_check_config_refuses_the_typo_and_every_command_does(tmp_path, capsys):
    path = tmp_path / 'typo.yaml'
    path.write_text(hexapod_text().replace('platform_joint_max_angle:',
                                           'platform_joint_max_angel:'))
    code, out, _ = stewart(capsys, 'check-config', path)
    assert code == 2
    assert ('error: platform_joint_max_angel: unknown parameter (did you mean '
            'platform_joint_max_angle?) (line 27)') in out
    # A pose the right file refuses for its platform joint angle only (beyond 40 degrees).
    pose = ['-0.15', '0', '0.5', '0', '0.0218149', '0', '0.9997620']
    code, out, _ = stewart(capsys, 'check-pose', '--config', HEXAPOD, '--pose', *pose)
    assert code == 1
    assert {v['limit'] for v in json.loads(out)['violations']} == {'platform_joint_angle'}
    code, _, err = stewart(capsys, 'check-pose', '--config', path, '--pose', *pose)
    assert code == 2 and 'platform_joint_max_angel: unknown parameter' in err
    path.write_text(path.read_text() + '    allow_unknown_parameters: true\n')
    code, out, _ = stewart(capsys, 'check-pose', '--config', path, '--pose', *pose)
    assert code == 0 and json.loads(out)['reachable'] is True


def test_utf16_files_are_read_as_the_nodes_read_them(tmp_path, capsys):
    path = tmp_path / 'utf16.yaml'
    path.write_bytes(hexapod_text().encode('utf-16'))
    code, out, _ = stewart(capsys, 'check-config', path)
    assert code == 0 and 'OK' in out


def test_alias_bomb_is_answered_at_once(tmp_path):
    lines = ['/**:', '  ros__parameters:', '    a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]']
    lines += [f'    a{k}: &a{k} [' + ', '.join([f'*a{k - 1}'] * 9) + ']' for k in range(1, 10)]
    path = tmp_path / 'bomb.yaml'
    path.write_text('\n'.join(lines) + '\n')
    # A process of its own: an expanding parser would run for minutes (timeout = a hang).
    done = subprocess.run([sys.executable, '-m', 'stewart_ros.cli', 'check-config',
                           str(path)], cwd=ROOT, capture_output=True, text=True, timeout=30)
    assert done.returncode == 2 and 'line 4: alias *a0' in done.stderr


@pytest.mark.parametrize('argv, fragment', [
    (['params', '--write', '/nonexistent/parameters.md'], 'cannot read'),
    (['params', '--readme', '/nonexistent/README.md'], 'cannot read'),
    (['params', '--write', '{tmp}'], 'cannot read'),
    (['params', '--write', '{tmp}/latin1.md'], 'not UTF-8'),
    (['params', '--write', '{tmp}/plain.md'], 'no <!-- params:begin -->'),
    (['fk', '--config', GENG, '--lengths', *PAPER, '--delta', 'inf'], '--delta'),
    (['fk', '--config', GENG, '--lengths', *PAPER, '--delta', 'nan'], '--delta'),
    (['fk', '--config', HEXAPOD, '--lengths', '1e308', *['0.6'] * 5], '--lengths'),
    (['workspace', '--config', HEXAPOD, '--orientation', '0', '0', '0', '0', '--no-plots'],
     '--orientation'),
    (['workspace', '--config', HEXAPOD, '--orientation', 'nan', '0', '0', '1', '--no-plots'],
     '--orientation'),
    (['workspace', '--config', HEXAPOD, '--out', '/dev/null', '--points', '5'], '--out'),
    (['workspace', '--config', HEXAPOD, '--points', '100000', '--no-plots'], '--points'),
    (['workspace', '--config', HEXAPOD, '--extent', 'inf', '--no-plots'], '--extent'),
    (['workspace', '--config', HEXAPOD, '--z', '1e308', '--no-plots'], '--z'),
    (['ik', '--config', HEXAPOD, '--pose', '0', '0', '1e308', '0', '0', '0', '1'], '--pose'),
    (['ik', '--config', HEXAPOD, '--pose', '0', '0', '0.55', '0', '0', '0', '1', '--twist',
      '1e308', '0', '0', '0', '0', '0'], '--twist'),
    (['ik', '--config', HEXAPOD, '--pose', '0', '0', '0.55', '0', '0', '0', '1',
      '--work-frame-pose', '0', '0', 'nan', '0', '0', '0', '1'], '--work-frame-pose'),
    (['check-trajectory', '--config', HEXAPOD, '--trajectory', '{tmp}/ok.csv',
      '--tool-frame-pose', '0', '0', '0', '0', '0', '0', '3'], '--tool-frame-pose'),
    (['workspace', '--config', HEXAPOD, '--no-plots', '--work-frame-pose', '1e308', '0', '0',
      '0', '0', '0', '1'], '--work-frame-pose'),
    (['check-pose', '--config', HEXAPOD, '--pose', '0', '0', '0.55', '0', '0', '0', '1',
      '--from-pose', '0', '0', '0.55', '0', '0', '0', '1'], '--from-pose'),
    (['dynamics', '--config', HEXAPOD, '--trajectory', '{tmp}/ok.csv', '--out',
      '/nonexistent/out.csv'], 'cannot write'),
    (['dynamics', '--config', HEXAPOD, '--trajectory', '{tmp}/ok.csv', '--out', '/dev/full'],
     'No space left'),
    (['dynamics', '--config', HEXAPOD, '--trajectory', '{tmp}/wide.csv'], 'field limit'),
    (['check-trajectory', '--config', HEXAPOD, '--trajectory', '{tmp}/wide.csv'],
     'field limit'),
    (['dynamics', '--config', HEXAPOD, '--trajectory', '{tmp}/fast.csv'],
     'line 3, column vx: 1e+308 m/s is outside [-1000, 1000] m/s'),
    (['dynamics', '--config', HEXAPOD, '--trajectory', '{tmp}/ragged.csv'],
     'line 3: 7 values, the header has 14'),
])
def test_bad_arguments_and_outputs_exit_2_with_a_reason(tmp_path, capsys, argv, fragment):
    (tmp_path / 'latin1.md').write_bytes('caf\xe9'.encode('latin-1'))
    (tmp_path / 'plain.md').write_text('# no block\n')
    row = '0,0,0,0.55,0,0,0,1,0,0,0,0,0,0'
    (tmp_path / 'ok.csv').write_text(f'{TRAJECTORY_HEADER}\n{row}\n0.1{row[1:]}\n')
    (tmp_path / 'wide.csv').write_text(f'{TRAJECTORY_HEADER}\n0,{"1" * 140000}\n')
    (tmp_path / 'fast.csv').write_text(f'{TRAJECTORY_HEADER}\n{row}\n'
                                       '0.1,0,0,0.55,0,0,0,1,1e308,0,0,0,0,0\n')
    (tmp_path / 'ragged.csv').write_text(f'{TRAJECTORY_HEADER}\n{row}\n0.1,0,0,0.55,0,0,0\n')
    argv = [a.replace('{tmp}', str(tmp_path)) if isinstance(a, str) else a for a in argv]
    code, out, err = stewart(capsys, *argv)
    assert code == 2 and fragment in err, (out, err)
    assert out == ''


def test_forces_that_are_not_finite_are_refused_not_written(tmp_path, capsys, monkeypatch):
    # Past the trajectory file's bounds (as a caller of the core could pass it), the
    # velocities overflow the model: the command refuses instead of writing inf/NaN.
    n = 3
    table = TrajectoryTable(np.arange(n) * 0.1, np.tile([0.0, 0.0, 0.55], (n, 1)),
                            np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)),
                            np.tile([1e308, 0.0, 0.0, 0.0, 0.0, 0.0], (n, 1)), None, None)
    monkeypatch.setattr(dynamics_command, 'read_trajectory', lambda path: table)
    out_file = tmp_path / 'forces.csv'
    code, out, err = stewart(capsys, 'dynamics', '--config', HEXAPOD, '--trajectory', 'x.csv',
                             '--out', out_file)
    assert code == 2 and 'sample 0 (t = 0 s)' in err and 'not finite' in err
    assert not out_file.exists() and out == ''


def strict_json(text):
    def refuse(constant):
        raise ValueError(f'not JSON: {constant}')
    return json.loads(text, parse_constant=refuse)


def test_fk_json_agrees_with_the_exit_code_and_is_strict(capsys):
    code, out, _ = stewart(capsys, 'fk', '--config', GENG, '--lengths', *PAPER, '--near',
                           '0.5', '0.5', '0.9', '0', '0', '0', '1')
    data = strict_json(out)
    assert code == 1 and data['status'] == 'no_solution_in_delta'
    assert data['solver_status'] == 'ok' and data['selected']['status'] == data['status']
    code, out, _ = stewart(capsys, 'fk', '--config', GENG, '--lengths', *PAPER, '--near',
                           '0.1', '0.1', '0.3', '0', '0', '0', '1')
    data = strict_json(out)
    assert code == 0 and data['status'] == 'ok'
    # A 6-6 design solved by Newton: the next mode's distance is the certified lower bound.
    code, out, _ = stewart(capsys, 'fk', '--config', HEXAPOD, '--lengths', *['0.6097469'] * 6,
                           '--near', '0', '0', '0.55', '0', '0', '0', '1')
    data = strict_json(out)
    assert code == 0 and data['selected']['next_distance_kind'] == 'lower_bound'
    assert data['selected']['next_distance'] > 0.01
    # No next mode known at all (Newton far from where it can certify): null, not inf.
    code, out, _ = stewart(capsys, 'fk', '--config', HEXAPOD, '--lengths', *['0.6097469'] * 6,
                           '--near', '0', '0', '0.55', '0', '0', '0', '1', '--delta', '0.5')
    data = strict_json(out)
    assert code == 0 and data['selected']['next_distance_kind'] == 'unknown'
    assert data['selected']['next_distance'] is None
    assert 'inf' not in out and 'NaN' not in out


def test_a_closed_pipe_ends_every_output_quietly(tmp_path):
    rows = [f'{k * 0.01},0,0,0.55,0,0,0,1,0,0,0,0,0,0' for k in range(20000)]
    path = tmp_path / 'long.csv'
    path.write_text(TRAJECTORY_HEADER + '\n' + '\n'.join(rows) + '\n')
    env = dict(os.environ)
    for argv in (['dynamics', '--config', str(HEXAPOD), '--trajectory', str(path)],
                 ['params'], ['check-trajectory', '--config', str(HEXAPOD), '--trajectory',
                              str(path)]):
        process = subprocess.Popen([sys.executable, '-m', 'stewart_ros.cli', *argv], cwd=ROOT,
                                   env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        process.stdout.readline()       # the reader takes one line, then goes away (| head)
        process.stdout.close()
        _, err = process.communicate(timeout=60)
        assert b'Traceback' not in err and b'BrokenPipe' not in err, err
        assert process.returncode in (0, CLOSED_PIPE)


@pytest.mark.parametrize('node', ['ik_node', 'fk_node'])
def test_a_node_help_read_through_a_closed_pipe_ends_quietly(node):
    """``ik_node --help | head -1``: no traceback, the status of a closed pipe or 0."""
    code = f'import sys; from stewart_ros.nodes.{node} import main; sys.exit(main())'
    for _ in range(3):
        process = subprocess.Popen([sys.executable, '-c', code, '--help'], cwd=ROOT,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        process.stdout.close()          # the reader has gone before the usage is written
        _, err = process.communicate(timeout=60)
        assert b'Traceback' not in err and b'BrokenPipe' not in err, err
        assert process.returncode == CLOSED_PIPE


@pytest.mark.parametrize('command', [
    ['stewart_demo', '--duration', '2', '--no-plots'],
    ['stewart', 'params'],
])
def test_other_entry_points_end_quietly_on_a_closed_pipe(command):
    """The demo's summary and the parameter reference into a reader that stops at once."""
    exe = Path(sys.executable).with_name(command[0])
    process = subprocess.run(f'{exe} {" ".join(command[1:])} | head -c 1 > /dev/null',
                             shell=True, capture_output=True, text=True, timeout=120,
                             executable='/bin/bash', env=dict(os.environ, PYTHONUNBUFFERED='0'))
    assert 'Traceback' not in process.stderr and 'BrokenPipe' not in process.stderr, \
        process.stderr


@pytest.mark.parametrize('argv, fragment', [
    (['check-config', '/dev/zero'], '/dev/zero: larger than'),
    (['check-pose', '--config', '/dev/zero', '--pose', '0', '0', '0.55', '0', '0', '0', '1'],
     '/dev/zero: larger than'),
    (['check-trajectory', '--config', str(HEXAPOD), '--trajectory', '/dev/zero'],
     '/dev/zero: line 1: longer than'),
    (['dynamics', '--config', str(HEXAPOD), '--trajectory', '/dev/zero'],
     '/dev/zero: line 1: longer than'),
    (['params', '--write', '/dev/zero'], '--write /dev/zero: not a regular file'),
])
def test_an_endless_input_file_is_refused_not_read_forever(argv, fragment):
    # A process of its own: reading an endless stream whole would never end (timeout).
    done = subprocess.run([sys.executable, '-m', 'stewart_ros.cli', *argv], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and fragment in done.stderr, done.stderr
    assert 'Traceback' not in done.stderr


#: Entry points whose output goes to stdout, as shell words (the venv's console scripts).
OUTPUTS = {
    'ik': ['stewart', 'ik', '--config', str(HEXAPOD), '--pose', '0', '0', '0.55', '0', '0',
           '0', '1'],
    'params': ['stewart', 'params'],
    'help': ['stewart', '--help'],
    'node-help': ['ik_node', '--help'],
    'bench-help': ['stewart_bench', '--help'],
}


@pytest.mark.parametrize('entry', sorted(OUTPUTS))
@pytest.mark.parametrize('redirect', ['> /dev/full', '>&-'], ids=['full-disk', 'closed'])
def test_an_output_that_cannot_be_written_is_one_line_not_a_traceback(entry, redirect):
    """``> /dev/full`` and a closed stdout: one line saying so on stderr, exit status 2."""
    words = OUTPUTS[entry]
    exe = Path(sys.executable).with_name(words[0])
    process = subprocess.run(f'{exe} {" ".join(words[1:])} {redirect}', shell=True,
                             capture_output=True, text=True, timeout=60,
                             executable='/bin/bash')
    lines = process.stderr.splitlines()
    assert 'Traceback' not in process.stderr and len(lines) == 1, process.stderr
    assert process.returncode == 2
    assert lines[0].startswith(f'{words[0]}: cannot write the output: ')
    assert ('No space left on device' if 'full' in redirect else 'stdout is closed') in lines[0]


@pytest.fixture
def fifo(tmp_path, monkeypatch):
    """Make a FIFO nobody writes to or reads; the wait for its end cut to 0.2 s."""
    monkeypatch.setattr(input_files, 'INPUT_WAIT', 0.2)
    path = tmp_path / 'fifo'
    os.mkfifo(path)
    done = threading.Event()

    def unblock():
        # Were the FIFO opened blocking (the fault), this ends the wait after 10 s, so that
        # the test fails instead of hanging: an end that opens it and closes it at once.
        if done.wait(10.0):
            return
        for flags in (os.O_WRONLY | os.O_NONBLOCK, os.O_RDONLY | os.O_NONBLOCK):
            try:
                os.close(os.open(path, flags))
            except OSError:
                pass
    thread = threading.Thread(target=unblock, daemon=True)
    thread.start()
    yield path
    done.set()
    thread.join()


@pytest.mark.parametrize('argv, fragment', [
    (['check-config', '{fifo}'], '{fifo}: cannot read: no end of the data after 0.2 s'),
    (['check-pose', '--config', '{fifo}', '--pose', '0', '0', '0.55', '0', '0', '0', '1'],
     '{fifo}: cannot read: no end of the data after 0.2 s'),
    (['check-trajectory', '--config', str(HEXAPOD), '--trajectory', '{fifo}'],
     '{fifo}: cannot read: no end of the data after 0.2 s'),
    (['dynamics', '--config', str(HEXAPOD), '--trajectory', '{tmp}/ok.csv', '--out', '{fifo}'],
     '--out {fifo}: cannot write: a FIFO nobody reads'),
    (['params', '--write', '{fifo}'], '--write {fifo}: not a regular file'),
], ids=['check-config', 'check-pose', 'check-trajectory', 'dynamics-out', 'params-write'])
def test_a_fifo_nobody_writes_or_reads_is_refused_in_a_bounded_time(tmp_path, capsys, fifo,
                                                                    argv, fragment):
    row = '0,0,0,0.55,0,0,0,1,0,0,0,0,0,0'
    (tmp_path / 'ok.csv').write_text(f'{TRAJECTORY_HEADER}\n{row}\n0.1{row[1:]}\n')
    argv = [a.replace('{fifo}', str(fifo)).replace('{tmp}', str(tmp_path)) for a in argv]
    start = time.monotonic()
    code, out, err = stewart(capsys, *argv)
    assert code == 2 and fragment.replace('{fifo}', str(fifo)) in err, err
    assert len(err.splitlines()) == 1 and out == ''
    assert time.monotonic() - start < 5.0


def test_a_fifo_or_a_pipe_that_delivers_is_read(tmp_path, capsys):
    # ``stewart check-config <(...)`` and a named FIFO its writer fills after a while.
    path = tmp_path / 'fifo'
    os.mkfifo(path)

    def write_later():
        time.sleep(0.3)
        with open(path, 'wb') as f:
            f.write(HEXAPOD.read_bytes())
    writer = threading.Thread(target=write_later)
    writer.start()
    code, out, _ = stewart(capsys, 'check-config', path)
    writer.join()
    assert code == 0 and 'OK' in out
    read_end, write_end = os.pipe()
    os.write(write_end, HEXAPOD.read_bytes())
    os.close(write_end)
    try:
        code, out, _ = stewart(capsys, 'check-config', f'/dev/fd/{read_end}')
    finally:
        os.close(read_end)
    assert code == 0 and 'OK' in out


@pytest.mark.parametrize('argv, fragment', [
    (['--duration', 'nan'], '--duration: nan is not in (0, 3600]'),
    (['--duration', '1e308'], '--duration: 1e+308 is not in (0, 3600]'),
    (['--duration', '-1'], '--duration: -1 is not in (0, 3600]'),
    (['--mode', 'servo', '--rate', '0'], '--rate: 0 is not in (1, 1000]'),
    (['--mode', 'servo', '--rate', '1e9'], '--rate: 1e+09 is not in (1, 1000]'),
    (['--scale', 'nan'], '--scale: nan is not in (0, 10]'),
    (['--scale', '1e308'], '--scale: 1e+308 is not in (0, 10]'),
    (['--out', '/dev/null'], '--out /dev/null: cannot make the folder: File exists'),
    (['--out', '/proc/no/such'], '--out /proc/no/such: cannot make the folder'),
], ids=['duration-nan', 'duration-huge', 'duration-negative', 'rate-zero', 'rate-huge',
        'scale-nan', 'scale-huge', 'out-a-device', 'out-impossible'])
def test_the_demo_refuses_absurd_options_before_it_runs(capsys, argv, fragment):
    # Before: tracebacks (NaN to int, a division by zero, a zero quaternion), a run with a
    # negative duration, a hang at 1e9 Hz, and plots that failed after the whole run.
    with pytest.raises(SystemExit) as stop:
        demo(argv)
    assert stop.value.code == 2
    out, err = capsys.readouterr()
    assert f'stewart_demo: error: {fragment}' in err and 'Traceback' not in err
    assert out == ''
