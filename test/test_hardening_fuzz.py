# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Property-based fuzzing of the node callbacks, the message conversions and the CSV reader.

The nodes are built once per module in a private context and their callbacks are called
directly with generated messages; every publish is captured. No exception may escape a
callback and every output must be valid (commands inside the strokes, finite values, an
estimated pose that reproduces the measured lengths).
"""

import math

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Transform, Twist, WrenchStamped
from hypothesis import example, given, HealthCheck, settings, strategies as st
import numpy as np
import pytest
import rclpy
from rclpy.context import Context
from sensor_msgs.msg import JointState

from stewart_ros.core.trajectory_csv import (ACCELERATION, POSE, read_trajectory,
                                             TrajectoryFileError, TWIST, WRENCH)
from stewart_ros.nodes.conversions import (MessageError, point_values, pose_arrays, pose_message,
                                           pose_stamped, trajectory_arrays)
from stewart_ros.nodes.dynamics_node import DynamicsNode
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from support.hardening import (assert_dynamics_outputs_safe, assert_fk_outputs_safe,
                               assert_ik_outputs_safe, capture, messages, pose_msg, twist_msg)
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides

from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

CONFIGS = {'geng': CONFIG_DIR / 'geng1992_example.yaml', 'hexapod': CONFIG_DIR / 'hexapod.yaml',
           'prs3': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

#: Any float, and small ones near the interesting range, and a few special values.
ANY = st.one_of(st.floats(), st.floats(-1.0, 1.0), st.sampled_from(
    [0.0, -0.0, 1.0, 1e-300, 1e300, -1e300, 1.7e308, math.nan, math.inf, -math.inf]))
SMALL = st.floats(-0.02, 0.02)


@pytest.fixture(scope='module')
def nodes():
    """Return the nodes of every mechanism (kind -> dict), built once in a private context."""
    context = Context()
    rclpy.init(context=context)
    built = []

    def make(cls, kind, **extra):
        node = cls(context=context, namespace=f'{cls.__name__.lower()}_{kind}',
                   parameter_overrides=overrides(CONFIGS[kind], **extra))
        built.append(node)
        return node, capture(node)
    try:
        yield {kind: {'ik': make(IKNode, kind), 'fk': make(FKNode, kind),
                      'dynamics': make(DynamicsNode, kind)} for kind in CONFIGS}
    finally:
        for node in built:
            node.destroy_node()
        rclpy.shutdown(context=context)


def _near(values, noise):
    return [v + d for v, d in zip(values, noise)]


def _unit_near(noise):
    q = _near([0.0, 0.0, 0.0, 1.0], noise)
    n = math.sqrt(sum(v * v for v in q))
    return [v / n for v in q]


@st.composite
def target_actions(draw, home):
    """Return a list of ('twist' | 'target', message) of near-valid and wild values."""
    actions = []
    for _ in range(draw(st.integers(1, 4))):
        frame = draw(st.sampled_from(['', 'base', 'base', 'base', 'world']))
        if draw(st.booleans()):
            actions.append(('twist', twist_msg(draw(st.lists(
                st.one_of(ANY, st.floats(-0.5, 0.5)), min_size=6, max_size=6)), frame)))
            continue
        if draw(st.booleans()):
            p = _near(home, draw(st.lists(SMALL, min_size=3, max_size=3)))
            q = _unit_near(draw(st.lists(st.floats(-0.05, 0.05), min_size=4, max_size=4)))
        else:
            p = draw(st.lists(ANY, min_size=3, max_size=3))
            q = draw(st.lists(ANY, min_size=4, max_size=4))
        actions.append(('target', pose_msg(p, q, frame=frame)))
    return actions


@pytest.mark.parametrize('kind', ['hexapod', 'prs3'])
def test_fuzz_ik_callbacks(nodes, kind):
    node, out = nodes[kind]['ik']
    home = node.geometry.home_position.tolist()

    @FUZZ
    @given(target_actions(home))
    def run(actions):
        out.clear()
        for what, msg in actions:
            (node._on_twist if what == 'twist' else node._on_target)(msg)
        assert_ik_outputs_safe(node, out)
        node._publish_diagnostics()
    run()


NAMES = st.sampled_from(['leg_1', 'leg_2', 'leg_3', 'leg_4', 'leg_5', 'leg_6', 'gripper', ''])


@st.composite
def joint_states(draw, names, home):
    """Return a JointState: the legs (shuffled, some missing or repeated) or random names."""
    if draw(st.booleans()):
        order = draw(st.permutations(list(range(len(names)))))
        chosen = [names[i] for i in order]
        positions = _near([home[i] for i in order], draw(st.lists(
            st.floats(-1e-3, 1e-3), min_size=len(names), max_size=len(names))))
        if draw(st.booleans()):
            chosen.append(draw(NAMES))
            positions.append(draw(ANY))
    else:
        chosen = draw(st.lists(NAMES, max_size=8))
        positions = draw(st.lists(st.one_of(ANY, st.floats(0.0, 1.0)), max_size=9))
    velocities = draw(st.one_of(st.just([]), st.lists(st.one_of(ANY, st.floats(-0.1, 0.1)),
                                                      max_size=9)))
    msg = JointState(name=chosen, position=positions, velocity=velocities)
    msg.header.stamp.sec = draw(st.integers(0, 3))
    msg.header.stamp.nanosec = draw(st.integers(0, 999_999_999))
    return msg


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_fuzz_fk_callback(nodes, kind):
    node, out = nodes[kind]['fk']
    names = list(node.mechanism.actuator_names)
    home = node.mechanism.home_actuators().tolist()

    @FUZZ
    @given(st.lists(joint_states(names, home), min_size=1, max_size=3))
    def run(states):
        for msg in states:
            out.clear()
            node._on_joint_states(msg)
            assert_fk_outputs_safe(node, out)
            poses = messages(out, 'estimated_pose')
            if poses:
                # A pose only from a well-formed message, and it reproduces its lengths.
                legs = [n for n in msg.name if n in names]
                assert sorted(legs) == sorted(names) and len(msg.position) == len(msg.name)
                lengths = [msg.position[list(msg.name).index(n)] for n in names]
                pose = poses[0].pose
                p, o = pose.position, pose.orientation
                answer = node.mechanism.ik(p.x, p.y, p.z, o.x, o.y, o.z, o.w)
                np.testing.assert_allclose(answer.commands, lengths, atol=1e-7)
        node._publish_diagnostics()
    run()


def _twist(values):
    t = Twist()
    t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z = values
    return t


@st.composite
def trajectories(draw, home):
    """Return a MultiDOFJointTrajectory of 0-4 points, near-valid or wild, parts missing."""
    msg = MultiDOFJointTrajectory()
    msg.header.frame_id = draw(st.sampled_from(['', 'base', 'base', 'world']))
    for _ in range(draw(st.integers(0, 4))):
        pt = MultiDOFJointTrajectoryPoint()
        near = draw(st.integers(0, 3)) > 0
        if draw(st.integers(0, 19)):
            tr = Transform()
            if near:
                p = _near(home, draw(st.lists(SMALL, min_size=3, max_size=3)))
                q = _unit_near(draw(st.lists(st.floats(-0.02, 0.02), min_size=4, max_size=4)))
            else:
                p = draw(st.lists(ANY, min_size=3, max_size=3))
                q = draw(st.lists(ANY, min_size=4, max_size=4))
            tr.translation.x, tr.translation.y, tr.translation.z = p
            tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w = q
            pt.transforms = [tr]
        for attr in ('velocities', 'accelerations'):
            if draw(st.booleans()):
                setattr(pt, attr, [_twist(draw(st.lists(
                    st.floats(-1.0, 1.0) if near else ANY, min_size=6, max_size=6)))])
        pt.time_from_start = Duration(sec=len(msg.points) if near else draw(
            st.integers(-2, 3)), nanosec=draw(st.integers(0, 999_999_999)))
        msg.points.append(pt)
    return msg


@pytest.mark.parametrize('kind', ['hexapod', 'prs3'])
def test_fuzz_dynamics_callbacks(nodes, kind):
    node, out = nodes[kind]['dynamics']
    home = node.geometry.home_position.tolist()
    wrench_values = st.lists(st.one_of(ANY, st.floats(-50.0, 50.0)), min_size=6, max_size=6)

    @FUZZ
    @given(trajectories(home), st.one_of(st.none(), wrench_values),
           st.sampled_from(['', 'base', 'platform', 'world']))
    def run(msg, wrench, frame):
        out.clear()
        if wrench is not None and node.dynamics.accepts_wrench:
            w = WrenchStamped()
            w.header.frame_id = frame
            f, m = w.wrench.force, w.wrench.torque
            f.x, f.y, f.z, m.x, m.y, m.z = wrench
            node._on_wrench(w)
        node._on_trajectory(msg)
        assert_dynamics_outputs_safe(node, out)
        node._publish_diagnostics()
    run()


@FUZZ
@given(trajectories([0.0, 0.0, 0.5]))
def test_fuzz_point_values_read_what_trajectory_arrays_read(msg):
    for pt in msg.points:
        values = point_values(pt)
        if values is None:
            with pytest.raises(MessageError):
                trajectory_arrays([pt])
            continue
        arrays = trajectory_arrays([pt])
        expected = (arrays.positions[0], arrays.quaternions[0],
                    None if arrays.missing_velocities else arrays.twists[0],
                    None if arrays.missing_accelerations else arrays.accelerations[0])
        for got, want in zip(values, expected):
            assert (got is None) == (want is None)
            if got is not None:
                np.testing.assert_array_equal(got, want)
                assert all(type(v) is float for v in got)


@FUZZ
@given(trajectories([0.0, 0.0, 0.5]))
def test_fuzz_trajectory_arrays_raise_only_message_error(msg):
    try:
        arrays = trajectory_arrays(msg.points)
    except MessageError as err:
        assert err.field.startswith('points[') and err.field.endswith('.transforms')
        return
    n = len(msg.points)
    assert arrays.positions.shape == (n, 3) and arrays.quaternions.shape == (n, 4)
    assert arrays.twists.shape == arrays.accelerations.shape == (n, 6)
    assert arrays.times.shape == (n,)
    assert set(arrays.missing_velocities) == {k for k, p in enumerate(msg.points)
                                              if not p.velocities}


@settings(FUZZ, max_examples=100)
@given(st.lists(ANY, min_size=3, max_size=3), st.lists(ANY, min_size=4, max_size=4),
       st.text(max_size=20))
def test_fuzz_pose_conversions_round_trip(p, q, frame):
    msg = pose_stamped(p, q, pose_msg([0, 0, 0], [0, 0, 0, 1]).header.stamp, frame)
    assert msg.header.frame_id == frame
    p2, q2 = pose_arrays(msg.pose)
    np.testing.assert_array_equal(p2, p)         # NaN compares equal here
    np.testing.assert_array_equal(q2, q)
    np.testing.assert_array_equal(pose_arrays(pose_message(p2, q2))[1], q)


COLUMNS = POSE + TWIST + ACCELERATION + WRENCH
CELLS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                  st.floats(-1.0, 1.0).map(repr), st.integers(-3, 3).map(str),
                  st.sampled_from(['', ' ', 'nan', 'inf', '-inf', '1e999', 'abc', '1_0', '#',
                                   '"1"', '0x10', '\t2']))


@st.composite
def csv_texts(draw):
    """Return CSV text: a header of known and odd columns, ragged rows, comments, junk."""
    if draw(st.integers(0, 9)) == 0:
        return draw(st.text(max_size=200))
    header = draw(st.lists(st.one_of(st.sampled_from(COLUMNS), st.text(max_size=4)),
                           max_size=16))
    if draw(st.booleans()):
        header = list(POSE) + draw(st.sampled_from([[], list(TWIST), list(TWIST + ACCELERATION),
                                                    list(ACCELERATION), list(WRENCH)]))
    lines = [','.join(header)]
    for _ in range(draw(st.integers(0, 5))):
        if draw(st.integers(0, 7)) == 0:
            lines.append(draw(st.sampled_from(['', '# comment', ',,,'])))
            continue
        size = len(header) if draw(st.booleans()) else draw(st.integers(0, 20))
        lines.append(','.join(draw(st.lists(CELLS, min_size=size, max_size=size))))
    return '\n'.join(lines) + draw(st.sampled_from(['', '\n', '\r\n']))


@FUZZ
@given(csv_texts())
def test_fuzz_read_trajectory_raises_only_trajectory_file_error(tmp_path_factory, text):
    path = tmp_path_factory.mktemp('csv') / 'trajectory.csv'
    path.write_text(text, encoding='utf-8')
    try:
        table = read_trajectory(path)
    except TrajectoryFileError as err:
        assert str(path) in str(err)
        return
    n = len(table)
    assert n >= 1 and table.positions.shape == (n, 3)
    assert np.all(np.diff(table.t) > 0.0)
    np.testing.assert_allclose(np.linalg.norm(table.quaternions, axis=1), 1.0, atol=1e-12)
    for extra in (table.twists, table.accelerations, table.wrenches):
        assert extra is None or (extra.shape == (n, 6) and np.all(np.isfinite(extra)))


@pytest.fixture(scope='module')
def viewers():
    """Return a marker_node and a sim_node of the hexapod and of the 3-PRS, built once."""
    from stewart_ros.nodes.marker_node import MarkerNode
    from stewart_ros.nodes.sim_node import SimNode
    context = Context()
    rclpy.init(context=context)
    built = {}
    try:
        for kind in ('hexapod', 'prs3'):
            for cls in (MarkerNode, SimNode):
                node = cls(context=context, namespace=f'{cls.__name__.lower()}_{kind}',
                           parameter_overrides=overrides(CONFIGS[kind], marker_rate=1000.0)
                           if cls is MarkerNode else overrides(CONFIGS[kind]))
                built[cls.__name__, kind] = (node, capture(node))
        yield built
    finally:
        for node, _ in built.values():
            node.destroy_node()
        rclpy.shutdown(context=context)


@pytest.mark.parametrize('kind', ['hexapod', 'prs3'])
def test_fuzz_marker_and_sim_callbacks(viewers, kind):
    from std_msgs.msg import Float64MultiArray
    markers, marker_out = viewers['MarkerNode', kind]
    sim, sim_out = viewers['SimNode', kind]
    m = sim.mechanism

    @settings(FUZZ, max_examples=100)
    @given(st.one_of(st.lists(ANY, min_size=3, max_size=3), st.lists(SMALL, min_size=3,
                                                                     max_size=3)),
           st.lists(ANY, min_size=4, max_size=4),
           st.lists(st.one_of(ANY, st.floats(-1.0, 1.0)), max_size=7))
    @example([0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0], [])      # out of a 3-PRS's reach
    def run(p, q, command):
        marker_out.clear()
        sim_out.clear()
        if p[2] == p[2] and abs(p[2]) < 0.1:
            p = [p[0], p[1], p[2] + float(m.geometry.home_position[2])]
        markers._last_ns = None          # every example drawn, not one per millisecond
        markers._on_pose(pose_msg(p, q))
        for array in messages(marker_out, 'markers'):
            for marker in array.markers:
                xyz = [v for pt in marker.points for v in (pt.x, pt.y, pt.z)]
                assert all(math.isfinite(v) for v in xyz)
                assert all(0.0 <= c.r <= 1.0 and 0.0 <= c.g <= 1.0 for c in marker.colors)
        sim._on_command(Float64MultiArray(data=command))
        sim._step()
        for state in messages(sim_out, 'joint_states'):
            assert np.all(np.isfinite(state.position)) and np.all(np.isfinite(state.velocity))
            assert np.all(np.asarray(state.position) >= m.actuator_min - 1e-9)
            assert np.all(np.asarray(state.position) <= m.actuator_max + 1e-9)
    run()
