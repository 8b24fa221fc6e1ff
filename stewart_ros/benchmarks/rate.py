# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Highest rate each node sustains without loss on reliable QoS, next to a bare relay.

For each node of the soak (``ik_node``, ``fk_node`` with Newton and with the closed form,
``dynamics_node``; ``fk_node``'s ``joint_states`` made reliable; every topic under test
100 deep, as in the soak) and for a relay with the same input and output types and depth
in the same executor, the offered rate steps up from 250 Hz
by 1.5x until a stream fails, then is bisected three times
(:func:`stewart_ros.benchmarks.load.max_rate`). A stream passes when nothing is lost, the
sender kept the offered rate and at most 10 ms of stream is unanswered when it ends. The
figure is the highest rate that passed; the relay's is the ceiling the probe, the executor
and DDS leave on this machine (when the relay's search ends because the sender cannot
offer more, the relay's figure is a lower bound). Target: 1000 Hz.
"""

from stewart_ros.benchmarks.latency import Relay
from stewart_ros.benchmarks.load import max_rate, PERIOD_SAMPLES, Session
from stewart_ros.benchmarks.soak import DEPTH, node_cases
from stewart_ros.benchmarks.timing import Row

#: Target of every node, Hz.
TARGET = 1000.0


def search(factory, inputs, outputs, quick: bool):
    """Rate searches of a node and of a relay of the same types, in one executor."""
    (in_type, in_topic, make_input), = inputs
    (out_type, out_topic), = outputs
    relay_output = out_type()

    def relay(ctx):
        return Relay(in_type, out_type, lambda: relay_output, depth=DEPTH, context=ctx)

    step_s = 0.5 if quick else 2.0
    with Session([factory, relay]) as session:
        node_load = session.load(inputs, outputs)
        relay_load = session.load([(in_type, 'relay_in', make_input)],
                                  [(out_type, 'relay_out')])
        for load in (node_load, relay_load):
            if not load.wait_connected():
                raise RuntimeError('the nodes under test were not discovered')
        # Both loads draw inputs from one stream: the relay continues where the node ended.
        node = max_rate(node_load, step_s=step_s)
        relay_load.next_index = node_load.next_index
        baseline = max_rate(relay_load, step_s=step_s)
    return node, baseline


def run(config, quick: bool = False) -> list:
    """Rows: highest sustained rate of each node, the relay as baseline."""
    rows = []
    for label, factory, inputs, outputs in node_cases(config.parent, PERIOD_SAMPLES):
        node, relay = search(factory, inputs, outputs, quick)
        name = f'{label}: highest rate without loss'
        if relay.sender_limited:
            name += ' (relay: sender-limited)'
        rows.append(Row(name, node.rate, 'Hz', TARGET, 'relay', relay.rate,
                        lower_is_better=False))
    return rows
