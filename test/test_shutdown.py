# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Clean shutdown: SIGINT or SIGTERM at a random moment ends every process with exit code 0.

``stewart_bringup`` with every node (``sim_node`` publishing at 200 Hz, ``fk_node`` and
``marker_node`` answering it) is started and stopped 50 times, two processes at a time (one
namespace each), each stopped by SIGINT at a random moment after it reported that it runs;
then each node's own console script is stopped by SIGINT and by SIGTERM. No run may print
a traceback or a FATAL line, and each must exit 0 within a few seconds. Before the fix,
12-14 of 20 bringup runs stopped 1-4 s after start ended in ``[FATAL] [fk_node]: Exception
in 'subscriptions' callback: Failed to publish: publisher's context is invalid``: rclpy's
signal handler shuts the context down from a thread of its own while a callback runs.
"""

import random
import signal
import time

import pytest
import rclpy
from rclpy.context import Context
from rclpy.node import Node

from stewart_ros.bringup import NODES
from support.mechanisms import CONFIG_DIR
from support.node_processes import NodeProcess, UNCLEAN, unclean_end

CONFIG = CONFIG_DIR / 'hexapod.yaml'
CYCLES = 50
PARALLEL = 2
#: Latest moment of the signal after the process reports that it runs, s.
LATEST = 1.5
RUNNING = r'\[stewart_bringup\]: running '


def _bringup(k):
    return NodeProcess('stewart_bringup', [
        '--params-file', str(CONFIG), '--nodes', *NODES, '--ros-args', '-r',
        f'__ns:=/cycle_{k}'], tag=f'shutdown_cycle_{k % (2 * PARALLEL)}')


def test_bringup_of_every_node_stops_cleanly_on_sigint_at_a_random_moment():
    rng = random.Random(20261215)
    failures, delays = [], []
    t0 = time.monotonic()
    for first in range(0, CYCLES, PARALLEL):
        batch = [_bringup(k) for k in range(first, min(first + PARALLEL, CYCLES))]
        for process in batch:
            assert process.wait_for_output(RUNNING, timeout=60.0), process.output()[-2000:]
        for process in batch:
            delay = rng.uniform(0.0, LATEST)
            delays.append(delay)
            time.sleep(delay / len(batch))
            assert process.alive(), process.output()[-2000:]
            process.process.send_signal(signal.SIGINT)
        for process in batch:
            code = process.stop(None, timeout=10.0)
            verdict = unclean_end(process, code)
            if verdict:
                failures.append(verdict)
    elapsed = time.monotonic() - t0
    print(f'{CYCLES} bringup cycles in {elapsed:.1f} s, signals {min(delays):.2f} to '
          f'{max(delays):.2f} s after the start was reported')
    assert not failures, f'{len(failures)} of {CYCLES} unclean:\n' + '\n---\n'.join(failures)


def _wait_for_graph(names, timeout=60.0):
    """Wait until every (namespace, node name) is in the ROS graph."""
    context = Context()
    rclpy.init(context=context)
    node = Node('shutdown_watcher', context=context)
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if set(names) <= {(ns, n) for n, ns in node.get_node_names_and_namespaces()}:
                return True
            time.sleep(0.05)
        return False
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)


@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_each_node_stops_cleanly_on_a_signal(signum):
    rng = random.Random(int(signum))
    tag = signal.Signals(signum).name
    processes = {name: NodeProcess(name, ['--ros-args', '--params-file', str(CONFIG), '-r',
                                          f'__ns:=/{tag.lower()}'], tag=f'{name}_{tag}')
                 for name in NODES}
    try:
        assert _wait_for_graph([(f'/{tag.lower()}', name) for name in NODES]), {
            n: p.output()[-1000:] for n, p in processes.items()}
        for process in processes.values():
            time.sleep(rng.uniform(0.0, 0.3))
            assert process.alive(), process.output()[-2000:]
            process.process.send_signal(signum)
        verdicts = {name: unclean_end(p, p.stop(None, timeout=10.0))
                    for name, p in processes.items()}
    finally:
        for process in processes.values():
            process.stop(signal.SIGKILL)
    assert not any(verdicts.values()), verdicts


def test_the_demo_stops_on_sigint_without_a_traceback():
    process = NodeProcess('stewart_demo', ['--duration', '600', '--no-plots'],
                          tag='shutdown_demo')
    try:
        time.sleep(3.0)                 # started, and running the loop
        assert process.alive(), process.output()[-2000:]
        code = process.stop(signal.SIGINT, timeout=20.0)
    finally:
        process.stop(signal.SIGKILL)
    assert code == 130, process.output()[-2000:]
    assert 'stewart_demo: stopped' in process.output()
    assert not UNCLEAN.search(process.output()), process.output()[-2000:]
