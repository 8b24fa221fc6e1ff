# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Soak at 1 kHz: each node alone, then ik_node -> fk_node and dynamics_node together.

Every node runs in the process of the probe feeding it, on the events executor of
``stewart_bringup`` (see :mod:`stewart_ros.benchmarks.load`: inputs paced by the wall
clock, answers matched by stamp). Per node: ``ik_node`` (target poses), ``fk_node`` on the
hexapod (Newton) and on the 6-3 example of Geng et al. (closed form, every mode each cycle)
fed the IK lengths of the same motion, and ``dynamics_node`` (one-point setpoints: pose,
twist, acceleration). ``fk_node``'s ``joint_states`` subscription is sensor data (best
effort, depth 5) by default; here it is overridden to reliable through
``qos_overrides./joint_states.subscription.*``, so that every loss counts. Every topic
under test has a history depth of :data:`DEPTH` = 100, 100 ms of stream: this shared
virtual machine stalls the process for 10 ms and more several times a minute, and with the
nodes' default depth of 10 those stalls alone lose messages (a 120 s run at depth 10 lost
24 targets in ik_node and 359 measurements in fk_node, both keeping up otherwise). Then
the three together: targets into ``ik_node``, whose ``leg_lengths`` are remapped onto
``joint_states`` and feed ``fk_node``, and setpoints of the same samples into
``dynamics_node``; when that fails at 1 kHz, the highest rate the three sustain without
loss is searched for (:func:`stewart_ros.benchmarks.load.max_rate`). Last, the same three
nodes in one process of their own (as ``stewart_bringup`` runs them) and the probe in
another, as a control stack would feed them: the nodes' process then spends nothing on
producing the inputs and recording the answers (:func:`soak_nodes_process`); its RSS is
read from ``/proc``.

Figures and targets per stream:

* **rate**: answers per second between the first and the last answer; target 99.9 % of
  the offered 1000 Hz (a node that keeps up answers at the offered rate, within the
  jitter of the first and last latency over the window).
* **lost**: inputs never answered (after a drain); target 0 on reliable QoS.
* **backlog**: inputs queued when the last one went out (answered during the drain);
  target at most 10 (10 ms of stream: what is in flight within a latency, not a growing
  queue); and the **lag of the latest stamp** (the last input's latency).
* **longest stall**: the largest delay of an input behind its wall-clock deadline (the
  probe could not run: the process or the machine was busy), to tell a stall from a
  node that is too slow.
* **latency** median and p99 (arrival of the answer minus sending of the input; the two
  ends of a chain for ``fk_node`` behind ``ik_node``).
* **RSS growth**: VmRSS after the last input minus VmRSS after the warm-up (10 s, 1 s with
  ``--quick``), and per minute. Target: at most 1024 kB over the run. A leak retaining
  even 16 bytes per message (one float in a growing list costs 8–32) grows by 1.9 MB over
  the full 120 s at 1 kHz, so the bound catches per-message leaks of the full run, while
  leaving room for the one-off growth of allocator arenas and DDS pools, which is of the
  order of a few hundred kB here; with ``--quick`` (3 s) it only catches large leaks.
"""

import math
import multiprocessing
from pathlib import Path

import numpy as np
import rclpy

from stewart_ros.benchmarks.load import (max_rate, motion_stream, passes, PERIOD_SAMPLES, rss_kb,
                                         Session)
from stewart_ros.benchmarks.timing import Row
from stewart_ros.core.params import load_params_file
from stewart_ros.nodes.dynamics_node import DynamicsNode
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from stewart_ros.nodes.spin import make_executor
from stewart_ros.parameters import parameter_overrides

#: Offered rate, Hz.
RATE = 1000.0
#: Largest accepted RSS growth over a run, kB (see the module docstring).
RSS_LIMIT_KB = 1024.0
#: Largest accepted backlog when the last input goes out, inputs.
BACKLOG_LIMIT = 10
#: Fraction of the offered rate a node that keeps up delivers.
RATE_FRACTION = 0.999
#: History depth of every topic under test (see the module docstring).
DEPTH = 100
#: fk_node's joint_states subscription made reliable through the standard QoS parameter.
FK_RELIABLE = {'qos_overrides./joint_states.subscription.reliability': 'reliable'}


def ik_factory(config, **extra):
    """``factory(context)`` of an ik_node configured by ``config`` (plus ``extra``)."""
    params = dict(load_params_file(config), **extra.pop('params', {}))
    return lambda ctx: IKNode(context=ctx, parameter_overrides=parameter_overrides(params),
                              **extra)


def fk_factory(config, stream, **extra):
    """``factory(context)`` of an fk_node starting at the stream's first pose, reliable."""
    params = dict(load_params_file(config), fk_initial_pose=stream.initial_pose(0),
                  **FK_RELIABLE)
    params.update(extra.pop('params', {}))
    return lambda ctx: FKNode(context=ctx, parameter_overrides=parameter_overrides(params),
                              **extra)


def dynamics_factory(config, **extra):
    """``factory(context)`` of a dynamics_node configured by ``config``."""
    params = dict(load_params_file(config), **extra.pop('params', {}))
    return lambda ctx: DynamicsNode(context=ctx,
                                    parameter_overrides=parameter_overrides(params), **extra)


def _depths(depth):
    """Parameters giving the topics under test a history depth (None: the defaults)."""
    if depth is None:
        return {}, {}
    return {'qos_depth': depth}, {'qos_overrides./joint_states.subscription.depth': depth}


def node_cases(folder, count: int, depth: int = DEPTH) -> list:
    """
    ``(label, factory, inputs, outputs)`` of each node fed alone, with its stream ready.

    ``inputs`` and ``outputs`` are as :class:`stewart_ros.benchmarks.load.Load` takes them;
    ``depth`` is the history depth of the topics under test (None: the nodes' defaults).
    """
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import MultiDOFJointTrajectory
    hexapod, geng = folder / 'hexapod.yaml', folder / 'geng1992_example.yaml'
    s = motion_stream(hexapod, count)
    s63 = motion_stream(geng, count)
    deep, fk_deep = _depths(depth)
    return [
        ('ik_node', ik_factory(hexapod, params=deep),
         [(PoseStamped, 'target_pose', s.target_pose)], [(JointState, 'leg_lengths')]),
        ('fk_node (6-6 Newton)', fk_factory(hexapod, s, params=fk_deep),
         [(JointState, 'joint_states', s.joint_state)], [(PoseStamped, 'estimated_pose')]),
        ('fk_node (6-3 closed form)', fk_factory(geng, s63, params=fk_deep),
         [(JointState, 'joint_states', s63.joint_state)], [(PoseStamped, 'estimated_pose')]),
        ('dynamics_node', dynamics_factory(hexapod, params=deep),
         [(MultiDOFJointTrajectory, 'desired_trajectory', s.trajectory)],
         [(JointState, 'leg_forces')]),
    ]


def together_case(config, count: int, depth: int = DEPTH):
    """
    ``(factories, inputs, outputs)`` of ik_node -> fk_node and dynamics_node in one process.

    ``ik_node``'s ``leg_lengths`` is remapped onto ``joint_states`` (both JointState, leg
    names and lengths in m), which ``fk_node`` subscribes; the probe sends each target and
    the setpoint of the same sample together. ``depth``: history depth of every topic
    under test (None: the nodes' defaults, 5 for ``fk_node``'s reliable ``joint_states``).
    """
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import MultiDOFJointTrajectory
    s = motion_stream(config, count)
    deep, fk_deep = _depths(depth)
    factories = [ik_factory(config, params=deep,
                            cli_args=['--ros-args', '-r', 'leg_lengths:=joint_states']),
                 fk_factory(config, s, params=fk_deep), dynamics_factory(config, params=deep)]
    inputs = [(PoseStamped, 'target_pose', s.target_pose),
              (MultiDOFJointTrajectory, 'desired_trajectory', s.trajectory)]
    outputs = [(JointState, 'joint_states'), (PoseStamped, 'estimated_pose'),
               (JointState, 'leg_forces')]
    return factories, inputs, outputs


#: Output topic -> what the answer measures, in the three-node run.
TOGETHER_LABELS = {'joint_states': 'ik_node', 'estimated_pose': 'fk_node (after ik_node)',
                   'leg_forces': 'dynamics_node'}


def stream_rows(label, output, result, *, memory: bool = True) -> list:
    """Rows of one output of a soak stream (rate, loss, backlog, lag, latency, memory)."""
    lat = output.latencies
    rows = [
        Row(f'{label}: rate', output.rate, 'Hz', RATE_FRACTION * result.offered,
            lower_is_better=False),
        Row(f'{label}: lost', output.lost, 'msgs', 0),
        Row(f'{label}: backlog at end', output.backlog, 'msgs', BACKLOG_LIMIT),
        Row(f'{label}: lag of the latest stamp', output.latest_lag * 1e3, 'ms'),
        Row(f'{label}: latency median', float(np.median(lat)) * 1e6 if lat.size else math.nan,
            'us'),
        Row(f'{label}: latency p99', float(np.percentile(lat, 99)) * 1e6 if lat.size
            else math.nan, 'us'),
    ]
    if memory:
        rows += [Row(f'{label}: longest stall', result.late * 1e3, 'ms'),
                 Row(f'{label}: RSS growth', result.rss_growth, 'kB', RSS_LIMIT_KB),
                 Row(f'{label}: RSS growth per minute', result.rss_growth_per_minute,
                     'kB/min')]
    return rows


def soak(factories, inputs, outputs, *, duration: float, warmup: float, rate: float = RATE):
    """Offer ``duration`` s of inputs at ``rate`` to fresh nodes; return the StreamResult."""
    with Session(factories) as session:
        load = session.load(inputs, outputs)
        if not load.wait_connected():
            raise RuntimeError('the nodes under test were not discovered')
        load.spin_for(0.2)
        return load.offer(rate, int(rate * duration), warmup=int(rate * warmup))


def serve_until_stopped(make_nodes, ready, stop) -> None:
    """
    Spin ``make_nodes(context)`` on one events executor until ``stop`` (in a child process).

    :param ready: event set once the nodes spin; ``stop``: event that ends the spin.
    """
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    executor = make_executor('events', context)
    nodes = make_nodes(context)
    for node in nodes:
        executor.add_node(node)
    ready.set()
    try:
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.05)
    finally:
        for node in nodes:
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)


def _serve_together(config: str, count: int, depth, ready, stop) -> None:
    """Run the three nodes of :func:`together_case` on one events executor until ``stop``."""
    factories, _, _ = together_case(Path(config), count, depth)
    serve_until_stopped(lambda context: [make(context) for make in factories], ready, stop)


def soak_nodes_process(config, *, duration: float, warmup: float, rate: float = RATE,
                       depth: int = DEPTH, watch=None):
    """
    Soak ik_node -> fk_node and dynamics_node in a process of their own, fed from this one.

    The nodes' process is started with ``spawn`` (a fresh interpreter: its own rclpy);
    the probe here offers ``warmup`` s of the stream, reads the nodes' RSS, offers
    ``duration`` s more and reads it again.

    :param watch: optional ``{topic: hook}``, each hook called as ``hook(k, msg)`` with the
        answers to input ``k`` (see :meth:`stewart_ros.benchmarks.load.Load.watch`).

    :returns: ``(StreamResult of the measured part, RSS growth of the nodes' process, kB)``.
    """
    count = int(rate * (warmup + duration)) + 1
    ctx = multiprocessing.get_context('spawn')
    ready, stop = ctx.Event(), ctx.Event()
    process = ctx.Process(target=_serve_together, args=(str(config), count, depth, ready,
                                                        stop), daemon=True)
    process.start()
    try:
        if not ready.wait(120.0):
            raise RuntimeError('the process of the nodes did not start')
        _, inputs, outputs = together_case(config, count, depth)
        with Session([]) as session:
            load = session.load(inputs, outputs)
            for topic, hook in (watch or {}).items():
                load.watch(topic, hook)
            if not load.wait_connected(timeout=30.0):
                raise RuntimeError('the nodes under test were not discovered')
            load.spin_for(0.5)
            if warmup > 0.0:
                load.offer(rate, int(rate * warmup))
            rss_warm = rss_kb(process.pid)
            result = load.offer(rate, int(rate * duration))
            return result, rss_kb(process.pid) - rss_warm
    finally:
        stop.set()
        process.join(10.0)
        if process.is_alive():
            process.terminate()
            process.join(5.0)


def run(config, quick: bool = False) -> list:
    """Soak each node at 1 kHz, then the three together (rows as in the docstring)."""
    duration, warmup = (3.0, 1.0) if quick else (120.0, 10.0)
    count = int(RATE * duration) + 1
    rows = []
    for label, factory, inputs, outputs in node_cases(config.parent, count):
        result = soak([factory], inputs, outputs, duration=duration, warmup=warmup)
        (output,) = result.outputs.values()
        rows += stream_rows(f'{label} @ {RATE:.0f} Hz', output, result)
    factories, inputs, outputs = together_case(config, count)
    result = soak(factories, inputs, outputs, duration=duration, warmup=warmup)
    for topic, output in result.outputs.items():
        rows += stream_rows(f'together @ {RATE:.0f} Hz, {TOGETHER_LABELS[topic]}', output,
                            result, memory=False)
    rows += [Row(f'together @ {RATE:.0f} Hz: longest stall', result.late * 1e3, 'ms'),
             Row(f'together @ {RATE:.0f} Hz: RSS growth', result.rss_growth, 'kB',
                 RSS_LIMIT_KB),
             Row(f'together @ {RATE:.0f} Hz: RSS growth per minute',
                 result.rss_growth_per_minute, 'kB/min')]
    if not passes(result):
        motion_stream(config, PERIOD_SAMPLES)      # the search may run past `count` inputs
        with Session(factories) as session:
            load = session.load(inputs, outputs)
            load.wait_connected()
            search = max_rate(load, start=125.0, step_s=1.0 if quick else 10.0,
                              max_rate=RATE)
        rows.append(Row('together: highest rate without loss', search.rate, 'Hz', RATE,
                        lower_is_better=False))
    result, growth = soak_nodes_process(config, duration=duration, warmup=warmup)
    label = f'nodes process @ {RATE:.0f} Hz'
    for topic, output in result.outputs.items():
        rows += stream_rows(f'{label}, {TOGETHER_LABELS[topic]}', output, result,
                            memory=False)
    rows += [Row(f'{label}: longest stall of the probe', result.late * 1e3, 'ms'),
             Row(f'{label}: RSS growth of the nodes', growth, 'kB', RSS_LIMIT_KB)]
    return rows
