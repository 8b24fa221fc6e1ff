# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
sim_node and marker_node against hostile inputs (hexapod, 3-PRS): the matrix and bursts.

Every float field of their input at every extreme value, hostile headers, wrong sizes,
then 10 000 good and hostile inputs mixed. Callbacks are called directly. ``sim_node``
takes a command only when it has one finite value per actuator and never reports a position
outside the strokes or a speed above its limit; ``marker_node`` draws only a finite pose
with a unit quaternion in the base frame, with the platform joints where the pose puts them.
Every refusal is counted and reported on ``/diagnostics``.
"""

import math

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
import pytest
import rclpy
from rclpy.context import Context
from scipy.spatial.transform import Rotation
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from stewart_ros.nodes.marker_node import MarkerNode
from stewart_ros.nodes.sim_node import SimNode
from support.hardening import (capture, extreme_variants, finite, header_variants, HOSTILE_TEXTS,
                               Matrix, messages, pose_msg, rotation_matrix, statuses, values)
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides

CONFIGS = {'hexapod': CONFIG_DIR / 'hexapod.yaml', 'prs3': CONFIG_DIR / 'prs3_li_xu2005.yaml'}


@pytest.fixture(scope='module')
def nodes():
    """Return (node, captured output) per (class, kind), built once in a private context."""
    context = Context()
    rclpy.init(context=context)
    built = {}
    try:
        for kind, config in CONFIGS.items():
            for cls, extra in ((SimNode, {}), (MarkerNode, {'marker_rate': 1000.0})):
                node = cls(context=context, namespace=f'{cls.__name__.lower()}_{kind}',
                           parameter_overrides=overrides(config, **extra))
                built[cls, kind] = (node, capture(node))
        yield built
    finally:
        for node, _ in built.values():
            node.destroy_node()
        rclpy.shutdown(context=context)


def _diagnosed(node, out, counter):
    out.clear()
    node._publish_diagnostics()
    status = statuses(out)[-1]
    assert status.level == DiagnosticStatus.WARN
    assert int(values(status)[counter]) == node.report.rejected
    return values(status)


# -- sim_node -------------------------------------------------------------------------------


def judge_command(node, out, msg):
    """Check that a command is taken (finite, one per actuator) or refused; state physical."""
    m = node.mechanism
    n = len(m.actuator_names)
    rejected = node.report.rejected
    before = node.bank.command.copy()
    node._on_command(msg)
    data = list(msg.data)
    if len(data) == n and finite(data):
        assert node.report.rejected == rejected
        assert list(node.bank.command) == data
    else:
        assert node.report.rejected == rejected + 1
        assert np.array_equal(node.bank.command, before)
        _diagnosed(node, out, 'commands_rejected')
    out.clear()
    node._step()
    state = messages(out, 'joint_states')[0]
    position, velocity = np.array(state.position), np.array(state.velocity)
    assert list(state.name) == list(m.actuator_names)
    assert np.all(np.isfinite(position)) and np.all(np.isfinite(velocity))
    assert np.all(position >= m.actuator_min) and np.all(position <= m.actuator_max)
    assert np.all(np.abs(velocity) <= node.bank.params.max_rate * (1 + 1e-9))


def _command_variants(node):
    n = len(node.mechanism.actuator_names)
    good = Float64MultiArray(data=(node.mechanism.home_actuators() + 0.002).tolist())
    yield from ((case, msg) for case, _, msg in extreme_variants(good))
    for size in (0, n - 1, n + 1, 100_000):
        yield f'size={size}', Float64MultiArray(data=[0.6] * size)
    for label, text in HOSTILE_TEXTS.items():
        yield f'layout_label={label}', Float64MultiArray(
            data=list(good.data), layout=_layout(text))
    yield 'layout_absurd', Float64MultiArray(data=list(good.data), layout=_layout(
        'x', size=4_294_967_295, stride=4_294_967_295, offset=4_294_967_295))


def _layout(label, size=6, stride=6, offset=0):
    from std_msgs.msg import MultiArrayLayout
    return MultiArrayLayout(dim=[MultiArrayDimension(label=label, size=size, stride=stride)],
                            data_offset=offset)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_matrix_every_command_field_at_every_extreme(nodes, kind):
    node, out = nodes[SimNode, kind]
    matrix = Matrix()
    for case, msg in _command_variants(node):
        matrix.check(case, judge_command, node, out, msg)
    matrix.check('next good command', judge_command, node, out, Float64MultiArray(
        data=node.mechanism.home_actuators().tolist()))
    matrix.assert_clean()
    assert matrix.cases >= 7 * len(node.mechanism.actuator_names) + 10


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_burst_of_random_good_and_bad_commands(nodes, kind):
    node, out = nodes[SimNode, kind]
    rng = np.random.default_rng(18)
    pool = [msg for _, msg in _command_variants(node)]
    m = node.mechanism
    matrix = Matrix()
    out.copying = False             # each output is judged before the next input
    try:
        for k in range(10_000):
            if rng.random() < 0.5:
                msg = Float64MultiArray(data=rng.uniform(m.actuator_min, m.actuator_max)
                                        .tolist())
            else:
                msg = pool[rng.integers(len(pool))]
            matrix.check(k, judge_command, node, out, msg)
    finally:
        out.copying = True
    matrix.assert_clean()


# -- marker_node ----------------------------------------------------------------------------


def judge_pose(node, out, msg):
    """Check that a pose is drawn where it puts the platform joints, or refused."""
    m = node.mechanism
    out.clear()
    node._last_ns = None            # every input drawn, not one per millisecond
    rejected = node.report.rejected
    node._on_pose(msg)
    drawn = messages(out, 'markers')
    p, o = msg.pose.position, msg.pose.orientation
    values7 = (p.x, p.y, p.z, o.x, o.y, o.z, o.w)
    if drawn:
        assert node.report.rejected == rejected
        assert msg.header.frame_id in ('', m.geometry.base_frame)
        assert finite(values7) and abs(math.hypot(*values7[3:]) - 1.0) <= 1e-3
        markers = {mk.ns: mk for mk in drawn[0].markers}
        for mk in markers.values():
            assert mk.header.frame_id == m.geometry.base_frame
            assert (mk.header.stamp.sec, mk.header.stamp.nanosec) == (
                msg.header.stamp.sec, msg.header.stamp.nanosec)
            xyz = [v for pt in mk.points for v in (pt.x, pt.y, pt.z)]
            assert finite(xyz)
        q = np.array(values7[3:]) / math.hypot(*values7[3:])
        local = m.geometry.platform_points if m.has_parasitic_motion else \
            m.geometry.platform_joints
        joints = np.array(values7[:3]) + local @ rotation_matrix(q).T
        ends = np.array([[pt.x, pt.y, pt.z] for pt in markers['legs'].points])[1::2]
        for end in ends:        # each leg drawn ends at a platform joint
            assert np.min(np.linalg.norm(joints - end, axis=1)) < 1e-9
        return
    assert node.report.rejected == rejected + 1, 'not drawn and no refusal counted'
    assert len(': '.join(node.report.last_rejection)) < 2000
    assert _diagnosed(node, out, 'poses_rejected')['last_rejection']


def _good_pose(m, k=0):
    g = m.geometry
    wobble = 0.002 * math.sin(0.37 * k)
    return pose_msg(g.home_position + [wobble, -wobble, 0.003],
                    Rotation.from_euler('xy', [0.01 + wobble, -0.01]).as_quat(), sec=30 + k)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_matrix_every_pose_field_at_every_extreme(nodes, kind):
    node, out = nodes[MarkerNode, kind]
    good = _good_pose(node.mechanism)
    matrix = Matrix()
    for case, _, msg in extreme_variants(good, skip=('header',)):
        matrix.check(case, judge_pose, node, out, msg)
    for case, msg in header_variants(good):
        matrix.check(case, judge_pose, node, out, msg)
    matrix.check('empty frame id', judge_pose, node, out, _good_pose(node.mechanism))
    matrix.check('next good pose', judge_pose, node, out, good)
    matrix.assert_clean()
    assert matrix.cases > 55


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_burst_of_random_good_and_bad_poses(nodes, kind):
    node, out = nodes[MarkerNode, kind]
    m = node.mechanism
    rng = np.random.default_rng(19)
    pool = [msg for _, _, msg in extreme_variants(_good_pose(m), skip=('header',))]
    pool += [msg for _, msg in header_variants(_good_pose(m))]
    good = [_good_pose(m, k) for k in range(50)]
    matrix = Matrix()
    drawn = node.report.accepted
    out.copying = False             # each output is judged before the next input
    try:
        for k in range(10_000):
            source = good if rng.random() < 0.5 else pool
            matrix.check(k, judge_pose, node, out, source[rng.integers(len(source))])
    finally:
        out.copying = True
    matrix.assert_clean()
    assert node.report.accepted - drawn > 4000
