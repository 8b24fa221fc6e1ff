# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``examples/target_client.py`` against the suite over DDS (loopback), in processes of their own.

The suite runs as the README shows it (``stewart_bringup`` with ``ik_node``, ``sim_node``,
``fk_node``), the example as a separate process, and a probe here records what the suite
publishes. What the example prints is checked against things it does not compute: the
core's inverse kinematics of its targets (reachable or not, the pose a 3-PRS reaches), the
errors recomputed with scipy from the poses it prints, the estimates and measurements the
probe saw with the same stamps, and the actuator speed limit of ``sim_node``.
"""

import argparse
import ast
import importlib.util
import json
import os
import re
import signal
import subprocess
import sys
import time

from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.qos import QoSProfile
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.nodes.sim_params import PARAMETERS as SIM_PARAMETERS
from support.mechanisms import CONFIG_DIR, ROOT
from support.node_processes import environment, LOG_DIR, NodeProcess, UNCLEAN
from support.ros_harness import RosHarness

EXAMPLE = ROOT / 'examples' / 'target_client.py'
TARGETS_FILE = ROOT / 'examples' / 'targets.csv'
POSITION_TOLERANCE, ANGLE_TOLERANCE = 0.5e-3, 1e-3      # the example's defaults, m and rad
SIM_MAX_RATE = next(p.default for p in SIM_PARAMETERS if p.name == 'sim_max_rate')
#: Noise of the simulated measurements, m: the errors printed are then not zero.
NOISE = 5e-5


def start_suite(params_file, tag: str) -> NodeProcess:
    """Start the suite as the README shows, with noisy simulated actuators."""
    suite = NodeProcess('stewart_bringup', ['--params-file', params_file, '--nodes', 'ik_node',
                                            'sim_node', 'fk_node', '--ros-args', '-p',
                                            f'sim_noise_std:={NOISE}'], tag=tag)
    assert suite.wait_for_output(r'running ik_node, sim_node, fk_node'), suite.output()
    return suite


#: A text line of the example (``report``), as the README shows it.
TEXT_LINE = re.compile(r' {0,2}(\d+) (.{12}) (settled in \d+\.\d{3} s|NOT settled in \S+ s)  '
                       r'error \d\.\de[+-]\d\d m \d\.\de[+-]\d\d rad( \(to reachable_pose\))?  '
                       r'FK \w+(, certified unique|, not certified)?')


def load_example():
    """Import the example as a module (it is a script, not part of the package)."""
    spec = importlib.util.spec_from_file_location('target_client', EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Example:
    """The example in its own process; stdout and stderr in files under build/."""

    def __init__(self, *args, tag='target_client'):
        LOG_DIR.mkdir(parents=True, exist_ok=True)
        self.out, self.err = LOG_DIR / f'{tag}.out', LOG_DIR / f'{tag}.err'
        with open(self.out, 'wb') as out, open(self.err, 'wb') as err:
            self.process = subprocess.Popen([sys.executable, str(EXAMPLE), *map(str, args)],
                                            cwd=ROOT, env=environment(), stdout=out,
                                            stderr=err)

    def done(self) -> bool:
        return self.process.poll() is not None

    def stdout(self) -> str:
        return self.out.read_text(errors='replace')

    def stderr(self) -> str:
        return self.err.read_text(errors='replace')

    def results(self) -> list:
        return [json.loads(line) for line in self.stdout().splitlines() if line.strip()]

    def finish(self, timeout=120.0) -> int:
        try:
            return self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            raise


class Probe:
    """The probe's records of the suite's output, by stamp: estimated poses, measurements."""

    def __init__(self, ros: RosHarness):
        self.estimates, self.lengths = {}, {}
        deep = QoSProfile(depth=1000)           # reliable: nothing lost to the probe
        ros.probe.create_subscription(PoseStamped, 'estimated_pose', self._on_estimate, deep)
        ros.probe.create_subscription(JointState, 'joint_states', self._on_lengths, deep)

    def _on_estimate(self, msg):
        p, o = msg.pose.position, msg.pose.orientation
        self.estimates[(msg.header.stamp.sec, msg.header.stamp.nanosec)] = \
            [p.x, p.y, p.z, o.x, o.y, o.z, o.w]

    def _on_lengths(self, msg):
        self.lengths[(msg.header.stamp.sec, msg.header.stamp.nanosec)] = list(msg.position)


def poll(predicate, timeout=20.0) -> bool:
    """Wait until ``predicate()`` holds or ``timeout`` s pass (no ROS in this process)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return bool(predicate())


def errors(reference, estimate) -> tuple:
    """Position (m) and angle (rad) error, computed with numpy and scipy."""
    reference, estimate = np.asarray(reference), np.asarray(estimate)
    relative = Rotation.from_quat(reference[3:]).inv() * Rotation.from_quat(estimate[3:])
    return np.linalg.norm(estimate[:3] - reference[:3]), relative.magnitude()


def leg_tolerance(mechanism) -> float:
    """
    Largest difference of leg lengths between a pose and a measurement, m (hexapod).

    The pose within both tolerances of another, the measurement with its noise (5 sigma).
    """
    radius = np.linalg.norm(mechanism.geometry.platform_joints, axis=1).max()
    return POSITION_TOLERANCE + ANGLE_TOLERANCE * radius + 5 * NOISE


def run_against_suite(ros, probe, *args, tag):
    """Run the example while the probe spins; return it, finished."""
    example = Example('--json', *args, tag=tag)
    assert ros.wait_for(example.done, timeout=120.0), 'the example did not end'
    ros.spin_for(0.2)
    return example


def check_results(example, mechanism, probe, *, exact_pose: bool):
    """Check every settled result against the core and the probe's records."""
    previous = mechanism.home_actuators()
    largest = 0.0
    for r in example.results():
        target = np.asarray(r['target'])
        answer = mechanism.ik(*target.tolist())
        if r['outcome'] == 'unreachable':
            assert answer.violations, f'{r["label"]}: reachable for the core'
            assert 'max_length' in r['message'] or 'min_length' in r['message'], r
            continue
        assert r['outcome'] == 'settled', r
        assert not answer.violations, f'{r["label"]}: unreachable for the core'
        # The reference: the target itself, or the pose the core says a 3-PRS reaches.
        if exact_pose:
            assert r['reference_topic'] == 'target_pose'
            assert_allclose(r['reference'], target, atol=1e-15)
        else:
            assert r['reference_topic'] == 'reachable_pose'
            reached = np.concatenate(answer.reached)
            assert errors(r['reference'], reached)[0] < 1e-12
            assert errors(r['reference'], reached)[1] < 1e-12
        # The errors printed are those of the poses printed, and within the tolerances.
        position_error, angle_error = errors(r['reference'], r['estimate'])
        assert_allclose([r['position_error'], r['angle_error']],
                        [position_error, angle_error], rtol=1e-6, atol=1e-12)
        assert position_error <= POSITION_TOLERANCE and angle_error <= ANGLE_TOLERANCE, r
        largest = max(largest, position_error)
        # The estimate is one the suite published, and the measurement of its stamp.
        stamp = tuple(r['estimate_stamp'])
        assert probe.estimates[stamp] == r['estimate']
        measured = np.asarray(probe.lengths[stamp])
        assert_allclose(mechanism.ik(*r['estimate']).commands, measured, atol=1e-9)
        assert r['fk_status'] == 'ok', r
        # Settling took at least as long as the actuators need at their speed limit.
        if exact_pose:
            needed = (np.abs(np.asarray(answer.commands) - previous).max()
                      - leg_tolerance(mechanism)) / SIM_MAX_RATE
            assert r['settle_time'] >= needed - 0.01, (r['label'], r['settle_time'], needed)
            assert r['fk_certified'] == 'True'
        assert 0.0 <= r['settle_time'] <= 5.0
        previous = measured
    # The measurement noise shows in the errors: the comparisons above are not of zeros.
    assert largest > NOISE / 10


@pytest.mark.parametrize('config, exact_pose', [('hexapod.yaml', True),
                                                ('prs3_li_xu2005.yaml', False)])
def test_the_example_settles_on_every_target_of_the_running_suite(config, exact_pose):
    params_file = CONFIG_DIR / config
    mechanism = mechanism_from_file(params_file)
    suite = start_suite(params_file, f'example_suite_{config}')
    try:
        with RosHarness() as ros:
            probe = Probe(ros)
            example = run_against_suite(ros, probe, tag=f'example_builtin_{config}')
            assert example.process.returncode == 0, example.stderr()
            results = example.results()
            assert [r['label'] for r in results] == ['home', 'up 20 mm', 'x+15 y-10 mm',
                                                     'roll 3 deg', 'pitch-3 yaw5', 'home']
            check_results(example, mechanism, probe, exact_pose=exact_pose)
            assert '6 of 6 targets settled' in example.stderr()
            # The same results as text lines: the format the README shows.
            module, text = load_example(), argparse.Namespace(json=False, timeout=5.0)
            for r in results:
                line = module.report(module.Result(**r), text)
                assert TEXT_LINE.fullmatch(line), line
                assert ('(to reachable_pose)' in line) is not exact_pose
            assert not UNCLEAN.search(example.stderr() + example.stdout())
    finally:
        assert suite.stop() == 0
    assert not UNCLEAN.search(suite.output()), suite.output()


def test_the_targets_file_runs_and_an_unreachable_target_fails_the_run(tmp_path):
    params_file = CONFIG_DIR / 'hexapod.yaml'
    mechanism = mechanism_from_file(params_file)
    targets = tmp_path / 'targets.csv'
    targets.write_text(TARGETS_FILE.read_text() + 'too high,0.0,0.0,0.9,0.0,0.0,0.0\n'
                       'home,0.0,0.0,0.55,0.0,0.0,0.0\n')
    suite = start_suite(params_file, 'example_suite_file')
    try:
        with RosHarness() as ros:
            probe = Probe(ros)
            example = run_against_suite(ros, probe, '--targets', targets, tag='example_file')
            assert example.process.returncode == 1, example.stderr()
            results = example.results()
            assert [r['outcome'] for r in results] == ['settled'] * 6 + ['unreachable',
                                                                         'settled']
            check_results(example, mechanism, probe, exact_pose=True)
            assert '7 of 8 targets settled' in example.stderr()

            # A tolerance below the measurement noise: reported as not settled, exit code 1.
            one = tmp_path / 'one.csv'
            one.write_text('x,y,z,qx,qy,qz,qw\n0.0,0.0,0.56,0.0,0.0,0.0,1.0\n')
            example = run_against_suite(ros, probe, '--targets', one, '--position-tolerance',
                                        1e-9, '--timeout', 1.0, tag='example_timeout')
            assert example.process.returncode == 1, example.stderr()
            (r,) = example.results()
            assert r['outcome'] == 'timeout' and r['settle_time'] is None
            assert 1e-9 < r['position_error'] < POSITION_TOLERANCE
            assert r['fk_status'] == 'ok'
            assert '0 of 1 targets settled' in example.stderr()

            # SIGINT while it follows a target: a clean end, exit code 130.
            example = Example('--targets', targets, tag='example_sigint')
            assert ros.wait_for(lambda: 'settled in' in example.stdout(), timeout=30.0)
            example.process.send_signal(signal.SIGINT)
            assert ros.wait_for(example.done, timeout=10.0)
            assert example.process.returncode == 130
            assert 'interrupted at target' in example.stderr()
            assert not UNCLEAN.search(example.stderr() + example.stdout())
    finally:
        assert suite.stop() == 0


def test_without_the_suite_it_fails_cleanly_and_says_why():
    example = Example('--discovery-timeout', 1.5, tag='example_no_suite')
    assert example.finish(timeout=60.0) == 3
    err = example.stderr()
    assert 'the suite does not answer after 1.5 s' in err
    assert 'subscriber of target_pose' in err and 'stewart_bringup --params-file' in err
    assert example.stdout() == ''
    assert not UNCLEAN.search(err)


def test_sigint_while_waiting_for_the_suite_ends_it_cleanly():
    example = Example('--discovery-timeout', 60, tag='example_sigint_discovery')
    assert poll(lambda: 'waiting for the suite' in example.stderr()), example.stderr()
    example.process.send_signal(signal.SIGINT)
    assert example.finish(timeout=10.0) == 130
    assert 'interrupted' in example.stderr() and not UNCLEAN.search(example.stderr())


@pytest.mark.parametrize('content, message', [
    (b'x,y,z,qx,qy,qz,qw\n0,0,nan,0,0,0,1\n', 'line 2, column z: nan is not finite'),
    (b'x,y,z,qx,qy,qz,qw\n0,0,1e308,0,0,0,1\n', 'line 2, column z: 1e+308 is not finite'),
    (b'x,y,z,qx,qy,qz,qw\n0,0,0.55,0,0,0,0\n', 'line 2: quaternion norm 0 is not within'),
    (b'x,y,z,qx,qy,qz,qw\n0,0,0.55,0,0,1\n', 'line 2: 6 values, the header has 7'),
    (b'x,y,z,roll,pitch\n0,0,0.55,0,0\n', "line 1: header 'x,y,z,roll,pitch'"),
    (b'x,y,z,x,y,z,qw\n', 'expected x,y,z,qx,qy,qz,qw or x,y,z,roll,pitch,yaw'),
    (b'# only a comment\n', 'no header line'),
    (b'x,y,z,roll,pitch,yaw\n', 'no target after the header'),
    (b'x,y,z,roll,pitch,yaw\n0,0,abc,0,0,0\n', "column z: 'abc' is not a number"),
    (b'\x89PNG\r\n\x1a\n\xff\xfe', 'not a UTF-8 text file'),
    (b'x,y,z\x00,roll', 'not a text file'),
    (b'x,y,z,qx,qy,qz,qw\n0,0,0.55,0,0,0,' + b'1' * 200_000 + b'\n', 'line 2: not a CSV line'),
    (b'x,y,z,qx,qy,qz,qw,label\n0,0,0.55,0,0,0,1,"up\n0,0,0.56,0,0,0,1,down\n',
     'line 2: not a CSV line'),
], ids=['nan', '1e308', 'zero-quaternion', 'short-row', 'bad-header', 'duplicate-columns',
        'no-header', 'no-target', 'not-a-number', 'binary', 'nul', 'huge-field',
        'open-quote'])
def test_a_bad_targets_file_is_refused_before_anything_is_sent(tmp_path, content, message):
    path = tmp_path / 'targets.csv'
    path.write_bytes(content)
    result = subprocess.run([sys.executable, str(EXAMPLE), '--targets', str(path)], cwd=ROOT,
                            env=environment(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr
    assert 'waiting for the suite' not in result.stderr
    assert not UNCLEAN.search(result.stderr)


@pytest.mark.parametrize('args', [['--timeout', 'nan'], ['--hold', '-1'],
                                  ['--position-tolerance', 'inf'], ['--targets'],
                                  ['--ros-args', '-r', 'not-a-remap']],
                         ids=['timeout-nan', 'hold-negative', 'tolerance-inf', 'no-file',
                              'bad-ros-args'])
def test_a_bad_command_line_exits_2(args):
    result = subprocess.run([sys.executable, str(EXAMPLE), *args], cwd=ROOT,
                            env=environment(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert 'target_client' in result.stderr and not UNCLEAN.search(result.stderr)


@pytest.mark.parametrize('args, fragment', [
    (['--ros-args', '--log-level', 'warn', '--timeout', '5'],
     "unknown ROS arguments ['--timeout', '5'] after --ros-args"),
    (['--ros-args', '--log-level', 'warn', '--', '--timeout', 'nan'],
     '--timeout must be in (0, 3600], got nan'),
], ids=['option-inside-ros-args', 'option-after-closing-dashes'])
def test_options_are_read_as_rclpy_splits_the_command_line(args, fragment):
    # Before, everything after --ros-args went to rclpy: an option after a closing -- was
    # skipped without a word, and one inside the section ended in rcl's refusal.
    result = subprocess.run([sys.executable, str(EXAMPLE), *args], cwd=ROOT,
                            env=environment(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert fragment in result.stderr and not UNCLEAN.search(result.stderr)


def test_the_example_imports_only_rclpy_standard_messages_and_the_standard_library():
    tree = ast.parse(EXAMPLE.read_text(encoding='utf-8'))
    modules = {alias.name.split('.')[0] for node in ast.walk(tree)
               if isinstance(node, ast.Import) for alias in node.names}
    modules |= {node.module.split('.')[0] for node in ast.walk(tree)
                if isinstance(node, ast.ImportFrom)}
    assert modules - set(sys.stdlib_module_names) == {'rclpy', 'geometry_msgs',
                                                      'diagnostic_msgs', 'rcl_interfaces'}


def test_the_shipped_targets_file_is_reachable_for_the_hexapod_config():
    example = load_example()
    mechanism = mechanism_from_file(CONFIG_DIR / 'hexapod.yaml')
    targets = example.read_targets(str(TARGETS_FILE))
    assert len(targets) == 6
    for label, pose in targets:
        assert not mechanism.ik(*pose).violations, label


def test_rotations_agree_with_scipy(rng):
    example = load_example()
    for _ in range(200):
        rpy = rng.uniform(-np.pi, np.pi, 3)
        q = example.quaternion_from_rpy(*rpy)
        expected = Rotation.from_euler('xyz', rpy).as_quat()          # fixed axes x, y, z
        assert abs(abs(np.dot(q, expected)) - 1.0) < 1e-12
        q1, q2 = Rotation.random(2, random_state=rng).as_quat()
        product = Rotation.from_quat(q1) * Rotation.from_quat(q2)
        assert abs(abs(np.dot(example.quaternion_product(q1, q2), product.as_quat())) - 1) \
            < 1e-12
        assert_allclose(example.angle_between(q1, q2),
                        (Rotation.from_quat(q1).inv() * Rotation.from_quat(q2)).magnitude(),
                        atol=1e-12)
    # Tiny angles stay exact (no arccos of a number next to 1).
    tiny = Rotation.from_rotvec([1e-9, 0.0, 0.0]).as_quat()
    assert_allclose(example.angle_between([0.0, 0.0, 0.0, 1.0], tiny), 1e-9, rtol=1e-9)


def test_the_builtin_set_is_around_the_home_pose():
    example = load_example()
    home = (0.1, -0.2, 0.6) + tuple(Rotation.from_euler('z', 0.3).as_quat())
    targets = example.builtin_targets(home)
    assert targets[0][1] == pytest.approx(home) and targets[-1][1] == pytest.approx(home)
    _, up = targets[1]
    assert_allclose(up[:3], [0.1, -0.2, 0.62])
    _, pitched = targets[4]
    relative = Rotation.from_quat(pitched[3:]) * Rotation.from_quat(home[3:]).inv()
    assert_allclose(relative.as_euler('xyz'), [0.0, np.radians(-3.0), np.radians(5.0)],
                    atol=1e-12)


def test_the_readme_shows_the_output_of_the_example():
    text = (ROOT / 'README.md').read_text(encoding='utf-8')
    block = re.search(r'^```\n(target_client: waiting.*?)^```', text, re.S | re.M)
    assert block, 'README.md: no output block of the example'
    lines = block.group(1).splitlines()
    assert lines[0] == 'target_client: waiting for the suite (up to 10 s)'
    assert lines[-1] == (f'6 of 6 targets settled within {POSITION_TOLERANCE:g} m and '
                         f'{ANGLE_TOLERANCE:g} rad')
    labels = [label for label, *_ in load_example().BUILTIN]
    shown = [TEXT_LINE.fullmatch(line) for line in lines[1:-1] if line.strip() != '...']
    assert shown and all(shown), lines
    for match in shown:
        assert match.group(2).strip() == labels[int(match.group(1)) - 1]
        assert match.group(3).startswith('settled')


def test_json_lines_are_strict_json_and_text_lines_say_what_failed():
    example = load_example()
    result = example.Result(3, 'far', (0.0, 0.0, 0.9, 0.0, 0.0, 0.0, 1.0))

    def refuse(constant):
        raise AssertionError(f'not strict JSON: {constant}')
    line = example.report(result, argparse.Namespace(json=True, timeout=5.0))
    decoded = json.loads(line, parse_constant=refuse)
    assert decoded['position_error'] is None and decoded['outcome'] == 'timeout'
    text = example.report(result, argparse.Namespace(json=False, timeout=5.0))
    assert text == '  3 far          NOT settled in 5 s  no estimate  FK no status received'
    result.outcome, result.message = 'unreachable', 'ik_node: leg_1: max_length ...'
    text = example.report(result, argparse.Namespace(json=False, timeout=5.0))
    assert text == '  3 far          unreachable: ik_node: leg_1: max_length ...'
    assert example.shortened('x' * 500) == 'x' * (example.QUOTED_CHARS - 3) + '...'


@pytest.mark.parametrize('args, domain, fragment', [
    (['--ros-args', '-r', '__ns:=/\udcff'], None, 'argument 5 is not UTF-8 text'),
    ([], '-1', "ROS_DOMAIN_ID='-1' is not a domain id in [0, 232]"),
    ([], '999', "ROS_DOMAIN_ID='999' is not a domain id in [0, 232]"),
], ids=['not-utf8', 'domain-negative', 'domain-too-high'])
def test_what_rcl_would_misread_is_refused_before_ros_starts(args, domain, fragment):
    # Before: a traceback (UnicodeEncodeError), domain 0 without a word (-1), and Fast DDS
    # ending the process with its port error (999).
    env = environment()
    if domain is not None:
        env['ROS_DOMAIN_ID'] = domain
    result = subprocess.run([sys.executable, str(EXAMPLE), '--discovery-timeout', '1', *args],
                            cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert result.stderr == f'target_client: {fragment}\n'


def test_a_targets_file_that_is_a_fifo_is_refused_not_waited_for(tmp_path):
    # open() of a FIFO nobody writes to waited forever, before anything was said.
    path = tmp_path / 'targets.fifo'
    os.mkfifo(path)
    result = subprocess.run([sys.executable, str(EXAMPLE), '--targets', str(path)], cwd=ROOT,
                            env=environment(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert result.stderr == f'target_client: {path}: not a regular file\n'
