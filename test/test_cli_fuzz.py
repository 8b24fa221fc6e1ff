# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Fuzzing the ``stewart`` command: mutated shipped configs and trajectories, random arguments.

Each case runs ``python -m stewart_ros.cli`` in a process of its own with a timeout and must
end with a documented exit code (0, 1 or 2; check-config and params 0 or 2), never a
traceback and never a hang. CI size: ``STEWART_CLI_FUZZ_CASES`` cases (default 100, about
a minute on two cores); set it higher (and ``STEWART_CLI_FUZZ_SEED``) for a longer run.
"""

from concurrent.futures import ThreadPoolExecutor
import os
import random
import subprocess
import sys

import pytest

from support.mechanisms import CONFIG_DIR, ROOT

CASES = int(os.environ.get('STEWART_CLI_FUZZ_CASES', '100'))
SEED = int(os.environ.get('STEWART_CLI_FUZZ_SEED', '20261215'))
TIMEOUT = 60.0
CONFIGS = sorted(CONFIG_DIR.glob('*.yaml'))

#: Hostile spellings of values, in YAML and on the command line.
VALUES = ['1e308', '-1e308', '.nan', '.inf', '-.inf', 'nan', 'inf', '5e-324', '-0.0', '0', '1',
          '-1', '9' * 5000, '1e400', '0x10', '010', '1_000', 'text', '"0.5"', 'true', '~', '',
          '[]', '[1, 2]', '[0.0, 0.0, 0.0]', '[0, 0.5]', '[[1.0]]', '{a: 1}', '*x', '&x 1.0',
          '[' * 300 + ']' * 300, '!!str 1', "'", '"\\x00"', '\u00e9t\u00e9', '0.5']
NUMBERS = ['0', '1', '-1', '0.5', '0.55', '0.6097469', '1e308', '-1e308', 'nan', 'inf', '-inf',
           '5e-324', '-0', '1e-320', '1e3', 'x', '', '0x1p3', '3.14159', '0.3']
SUBCOMMANDS = ['ik', 'fk', 'dynamics', 'check-pose', 'check-trajectory', 'workspace',
               'check-config', 'params']
#: Home pose and actuator positions of each shipped config, to start near valid answers.
GENG_LENGTHS = ['0.313048', '0.362831', '0.339809', '0.455407', '0.474476', '0.315523']
HOMES = {'geng1992_example.yaml': (['0.1', '0.1', '0.3'], GENG_LENGTHS),
         'hexapod.yaml': (['0', '0', '0.55'], ['0.6097469'] * 6),
         'prs3_li_xu2005.yaml': (['0', '0', '0.46'], ['-0.058828'] * 3)}
#: Documented exit codes of each subcommand.
CODES = {'check-config': {0, 2}, 'params': {0, 2}}


def mutate_text(rng: random.Random, text: str) -> bytes:
    """Apply one to three random mutations to a params file."""
    lines = text.splitlines()
    for _ in range(rng.randint(1, 3)):
        k = rng.randrange(len(lines))
        kind = rng.randrange(8)
        if kind == 0 and ':' in lines[k]:                       # a hostile value
            key = lines[k].split(':', 1)[0]
            lines[k] = f'{key}: {rng.choice(VALUES)}'
        elif kind == 1:                                         # a line lost
            del lines[k]
        elif kind == 2:                                         # a line twice
            lines.insert(k, lines[k])
        elif kind == 3 and ':' in lines[k]:                     # a misspelled key
            key, rest = lines[k].split(':', 1)
            if len(key.strip()) > 2:
                i = rng.randrange(len(key.rstrip()) - len(key.strip()), len(key.rstrip()))
                key = key[:i] + rng.choice('aex_') + key[i + 1:]
            lines[k] = key + ':' + rest
        elif kind == 4:                                         # indentation broken
            lines[k] = ' ' * rng.randrange(8) + lines[k].lstrip()
        elif kind == 5:                                         # another mechanism
            lines.insert(k, '    mechanism: ' + rng.choice(['3prs', 'stewart', '6-6', '7']))
        elif kind == 6:                                         # a foreign key
            lines.insert(k, '    ' + rng.choice(['1: 2', 'null: 3', 'true:', 'a.b: 1',
                                                 'qos_overrides./x.publisher.depth: -1',
                                                 'allow_unknown_parameters: true',
                                                 'cartesian_max_tilt: 0.1',
                                                 'cartesian_z_range: [0.5, 0.4]',
                                                 'work_frame_pose: [0.0, 0.0, 0.1, 0.0, '
                                                 '0.0, 0.0, 1.0]']))
        else:
            lines.insert(k, rng.choice(['/**:', 'ik_node:', '  ros__parameters:', '- x']))
    data = ('\n'.join(lines) + '\n').encode('utf-8')
    if rng.random() < 0.1:                                      # bytes that are not text
        i = rng.randrange(len(data))
        data = data[:i] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 8))) + \
            data[i:]
    if rng.random() < 0.05:
        data = data[:rng.randrange(len(data))]
    return data


def trajectory(rng: random.Random, z: str) -> bytes:
    """Return a small trajectory file at height z, sometimes with hostile values or rows."""
    header = ['t', 'px', 'py', 'pz', 'qx', 'qy', 'qz', 'qw']
    if rng.random() < 0.7:
        header += ['vx', 'vy', 'vz', 'wx', 'wy', 'wz']
    if rng.random() < 0.4:
        header += ['ax', 'ay', 'az', 'dwx', 'dwy', 'dwz']
    if rng.random() < 0.2:
        header += ['fx', 'fy', 'fz', 'mx', 'my', 'mz']
    rows = []
    for k in range(rng.randint(1, 6)):
        row = dict.fromkeys(header, '0')
        row.update(t=f'{0.01 * k}', pz=z, qw='1')
        for _ in range(rng.choice([0, 0, 1, 2])):
            row[rng.choice(header)] = rng.choice(NUMBERS + ['1' * 140000])
        rows.append(','.join(row[name] for name in header))
    if rng.random() < 0.2:
        del header[rng.randrange(len(header))]
    return (','.join(header) + '\n' + '\n'.join(rows) + '\n').encode('utf-8')


def numbers(rng: random.Random, count: int, near=None) -> list:
    """Random numbers; near given, mostly those values with one or two changed."""
    if near is not None and rng.random() < 0.7:
        values = list(near)
        for _ in range(rng.choice([0, 0, 1, 2])):
            k = rng.randrange(len(values))
            values[k] = rng.choice(NUMBERS) if rng.random() < 0.5 else \
                f'{float(near[k]) + rng.gauss(0.0, 0.02):.6g}'
        return values
    if rng.random() < 0.1:
        count += rng.choice([-1, 1])
    return [rng.choice(NUMBERS) for _ in range(max(count, 0))]


def argument_vector(rng: random.Random, tmp_path, index: int) -> list:
    """Return a random command line of a random subcommand (its files under tmp_path)."""
    command = rng.choice(SUBCOMMANDS)
    config = rng.choice(CONFIGS)
    home, lengths = HOMES[config.name]
    if rng.random() < 0.5:
        mutated = tmp_path / f'config_{index}.yaml'
        mutated.write_bytes(mutate_text(rng, config.read_text(encoding='utf-8')))
        config = mutated
    argv = [command]
    if command == 'check-config':
        return argv + [str(config)]
    if command == 'params':
        if rng.random() < 0.5:
            readme = tmp_path / f'readme_{index}.md'
            readme.write_bytes(rng.choice([b'# x\n', b'<!-- params:begin -->\n<!-- '
                                           b'params:end -->\n', b'\xff\xfe']))
            argv += [rng.choice(['--write', '--readme']),
                     rng.choice([str(readme), str(tmp_path), '/nonexistent/r.md'])]
        return argv
    argv += ['--config', str(config)]
    pose = numbers(rng, 7, home + ['0', '0', '0', '1'])
    if command in ('ik', 'check-pose'):
        argv += ['--pose', *pose]
        if command == 'ik' and rng.random() < 0.5:
            argv += ['--twist', *numbers(rng, 6)]
        if rng.random() < 0.3:
            argv += ['--frame', rng.choice(['base', 'work', 'tool', 'tool', 'pivot'])]
        if rng.random() < 0.3:
            argv += [rng.choice(['--work-frame-pose', '--tool-frame-pose', '--from-pose']),
                     *numbers(rng, 7, ['0', '0', '0.05', '0', '0', '0', '1'])]
    elif command == 'fk':
        argv += ['--lengths', *numbers(rng, len(lengths), lengths)]
        if rng.random() < 0.5:
            argv += ['--near', *pose, '--delta', rng.choice(NUMBERS)]
        if rng.random() < 0.3:
            argv.append('--all')
    elif command in ('dynamics', 'check-trajectory'):
        path = tmp_path / f'trajectory_{index}.csv'
        path.write_bytes(trajectory(rng, home[2]))
        argv += ['--trajectory', str(path)]
        if command == 'dynamics' and rng.random() < 0.3:
            argv += ['--model', rng.choice(['lagrange', 'energy_balance', 'full', 'simplified',
                                            'bogus'])]
        if command == 'dynamics' and rng.random() < 0.3:
            argv += ['--out', rng.choice([str(tmp_path / f'out_{index}.csv'), '/dev/full',
                                          '/nonexistent/o.csv', str(tmp_path)])]
    else:
        argv += ['--points', rng.choice(['-1', '0', '3', '5', '5', '9', '1002', '1000000000']),
                 '--jobs', '1']
        if rng.random() < 0.5:
            argv += ['--z', *numbers(rng, 1, home[2:])]
        if rng.random() < 0.3:
            argv += ['--orientation', *numbers(rng, 4)]
        if rng.random() < 0.3:
            argv += ['--extent', rng.choice(NUMBERS)]
        argv += rng.choice([['--no-plots'], ['--no-plots'], ['--out', '/dev/null'],
                            ['--out', str(tmp_path / f'plots_{index}')]])
    if rng.random() < 0.05:
        argv.insert(rng.randrange(1, len(argv) + 1), rng.choice(['--bogus', '-h', '--']))
    return argv


def _run(argv):
    try:
        done = subprocess.run([sys.executable, '-m', 'stewart_ros.cli', *argv], cwd=ROOT,
                              capture_output=True, text=True, timeout=TIMEOUT,
                              errors='replace')
    except subprocess.TimeoutExpired:
        return argv, None, ''
    return argv, done.returncode, done.stderr


@pytest.mark.skipif(CASES <= 0, reason='STEWART_CLI_FUZZ_CASES=0')
def test_random_configs_and_arguments_never_crash_or_hang(tmp_path):
    rng = random.Random(SEED)
    cases = [argument_vector(rng, tmp_path, k) for k in range(CASES)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(_run, cases))
    failures = []
    for argv, code, err in results:
        allowed = CODES.get(argv[0], {0, 1, 2})
        if code is None:
            failures.append(f'hang (> {TIMEOUT:g} s): {argv}')
        elif 'Traceback' in err or code not in allowed:
            failures.append(f'exit {code}: {argv}\n{err[-2000:]}')
    assert not failures, f'{len(failures)} of {len(cases)} cases failed:\n' + '\n\n'.join(
        failures[:5])
    # The cases reach past argument parsing into every kind of answer.
    codes = [code for _, code, _ in results]
    assert {0, 2} <= set(codes)
