# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Soak of move mode: ``ik_node`` streaming one long move at 1 kHz, 120 s (3 s with --quick).

``ik_node`` (move mode, ``command_rate`` 1000 Hz) runs alone in a process of its own on the
events executor, as ``stewart_bringup`` runs it; a probe in this process sends one target
whose move lasts longer than the run (the tool's speed bound set so), counts every
``leg_length_commands`` it receives (reliable, depth 1000), then calls ``stop`` and reads the
node's own counts from ``/diagnostics``. Each command cycle is a Ruckig sample, the frames,
the actuator lengths, rates and accelerations, every limit check and four publications
(``leg_lengths``, ``leg_length_commands``, ``commanded_pose``; ``commanded_trajectory`` has
no subscriber here, so it is skipped as the node skips it).

Rows: **rate** of the commands received (target 99.9 % of 1000 Hz), **lost** (published by
the node minus received; target 0), the **late cycles** (a cycle more than 1.5 periods after
the previous one; the stream stays continuous in samples, a late cycle is late in time),
the **longest gap** between two cycles, both from the node's diagnostics. The baseline of
the rate, measured the same way just before: a bare rclpy node in a process of its own
whose 1 kHz timer publishes one constant ``leg_length_commands`` per tick (what this
machine's scheduling allows a Python timer, whatever the node computes).
"""

from contextlib import contextmanager
import multiprocessing
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import rclpy
from rclpy.context import Context
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from stewart_ros.benchmarks.soak import serve_until_stopped
from stewart_ros.benchmarks.timing import Row
from stewart_ros.core.params import load_params_file
from stewart_ros.nodes.ik_node import IKNode
from stewart_ros.parameters import parameter_overrides

RATE = 1000.0
#: Distance of the target from home, m (the speed bound makes the move outlast the run).
DISTANCE = 0.03


def _bare_node(context):
    """Return a node whose 1 kHz timer publishes one constant command per tick (baseline)."""
    node = rclpy.create_node('bare_timer', context=context)
    pub = node.create_publisher(Float64MultiArray, 'leg_length_commands', QoSProfile(
        depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    msg = Float64MultiArray(data=[0.6] * 6)
    node.create_timer(1.0 / RATE, lambda: pub.publish(msg))
    return node


def _serve(config: str, duration: float, ready, stop, bare: bool = False) -> None:
    """Run ik_node in move mode (or the bare timer) until ``stop`` is set (a child process)."""
    params = dict(load_params_file(config))
    params.update(motion_mode='move', command_rate=RATE, diagnostics_period=0.5,
                  qos_depth=1000, max_linear_velocity=DISTANCE / (duration + 5.0),
                  move_max_duration=3600.0)
    serve_until_stopped(lambda context: [_bare_node(context) if bare else IKNode(
        context=context, parameter_overrides=parameter_overrides(params))], ready, stop)


def _values(inbox) -> dict:
    for array in reversed(inbox):
        for s in array.status:
            if s.name.startswith('ik_node'):
                return {kv.key: kv.value for kv in s.values}
    return {}


def _spin_until(executor, predicate, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not predicate():
        executor.spin_once(timeout_sec=0.01)
    return predicate()


@contextmanager
def _session(config, duration: float, bare: bool):
    """
    Start the server process and a probe counting its ``leg_length_commands``.

    Yields ``(executor, probe node, received)`` (``received[0]``: messages so far).
    """
    spawn = multiprocessing.get_context('spawn')
    ready, stop = spawn.Event(), spawn.Event()
    server = spawn.Process(target=_serve, args=(str(config), duration, ready, stop, bare))
    server.start()
    context = Context()
    rclpy.init(context=context)
    probe = rclpy.create_node('move_soak_probe', context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(probe)
    try:
        received = [0]
        probe.create_subscription(Float64MultiArray, 'leg_length_commands',
                                  lambda _: received.__setitem__(0, received[0] + 1),
                                  QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
        if not ready.wait(60.0):
            raise RuntimeError('the node process did not come up')
        yield executor, probe, received
    finally:
        stop.set()
        server.join(30.0)
        probe.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)


def _rate_over(executor, received, duration: float) -> float:
    """Spin for ``duration`` s; return the rate (Hz) of the messages received meanwhile."""
    t0, n0 = time.monotonic(), received[0]
    _spin_until(executor, lambda: False, duration)
    return (received[0] - n0) / (time.monotonic() - t0)


def _bare_rate(config, duration: float) -> float:
    """Rate (Hz) at which a probe receives the bare 1 kHz timer's messages."""
    with _session(config, duration, True) as (executor, _, received):
        if not _spin_until(executor, lambda: received[0] > 0, 30.0):
            raise RuntimeError('the bare timer did not come up')
        return _rate_over(executor, received, duration)


def run(config, quick: bool = False) -> list:
    """Soak ``ik_node``'s move stream; return the rows."""
    duration = 3.0 if quick else 120.0
    baseline = _bare_rate(config, duration)
    with _session(config, duration, False) as (executor, probe, received):
        diagnostics = []
        probe.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, 100)
        target = probe.create_publisher(PoseStamped, 'target_pose', 10)
        client = probe.create_client(Trigger, 'stop')
        if not _spin_until(executor, lambda: target.get_subscription_count()
                           and client.service_is_ready()
                           and probe.count_publishers('leg_length_commands'), 30.0):
            raise RuntimeError('ik_node did not come up')
        home = load_params_file(config)['home_pose']
        msg = PoseStamped()
        msg.pose.position.x = float(home[0]) + DISTANCE
        msg.pose.position.y, msg.pose.position.z = float(home[1]), float(home[2])
        msg.pose.orientation.w = 1.0
        target.publish(msg)
        _spin_until(executor, lambda: received[0] > 0, 10.0)
        rate = _rate_over(executor, received, duration)
        future = client.call_async(Trigger.Request())
        _spin_until(executor, future.done, 10.0)
        _spin_until(executor, lambda: _values(diagnostics).get('motion_state') == 'idle'
                    and int(_values(diagnostics).get('command_cycles', -1)) == received[0],
                    5.0)
        values = _values(diagnostics)
    cycles = int(values.get('command_cycles', 0))
    label = f'ik_node move stream @ {RATE:.0f} Hz, {duration:.0f} s'
    return [Row(f'{label}: rate', rate, 'Hz', 0.999 * RATE, 'bare 1 kHz rclpy timer', baseline,
                lower_is_better=False),
            Row(f'{label}: lost', cycles - received[0], 'msgs', 0),
            Row(f'{label}: commands', received[0], 'msgs'),
            Row(f'{label}: late cycles (> 1.5 periods)', int(values.get(
                'late_command_cycles', 0)), 'cycles'),
            Row(f'{label}: longest gap between cycles', float(values.get(
                'max_command_gap', 'nan')) * 1e3, 'ms')]
