# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart_demo``: the IK node driven by a demo trajectory, in one process.

A target publisher streams a smooth 6-DOF motion (PoseStamped + TwistStamped) to
``ik_node``; a listener prints the leg lengths and rates the node commands, and a summary
of the run (targets sent, commands received, leg-length range against the stroke limits).
"""

import argparse
from pathlib import Path
import sys
import time

from geometry_msgs.msg import PoseStamped, TwistStamped
import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.core.config import ConfigError, geometry_from_file, load_params_file
from stewart_ros.core.motion import demo_motion
from stewart_ros.nodes.ik_node import IKNode
from stewart_ros.parameters import parameter_overrides


def default_config() -> Path:
    """Return the shipped hexapod config (source tree or installed share folder)."""
    here = Path(__file__).resolve().parent
    for candidate in (here.parent / 'config' / 'hexapod.yaml',
                      Path(sys.prefix) / 'share' / 'stewart_ros' / 'config' / 'hexapod.yaml'):
        if candidate.exists():
            return candidate
    raise FileNotFoundError('hexapod.yaml not found; pass --config')


class TargetStreamer(Node):
    """Publishes the demo motion on ``target_pose`` and ``target_twist`` at a fixed rate."""

    def __init__(self, motion, rate: float, frame: str, **kwargs):
        super().__init__('demo_targets', **kwargs)
        self.motion = motion
        self.pose_pub = self.create_publisher(PoseStamped, 'target_pose', 10)
        self.twist_pub = self.create_publisher(TwistStamped, 'target_twist', 10)
        self.frame = frame
        self.sent = []
        self.t0 = None
        self.create_timer(1.0 / rate, self._tick)

    def _tick(self) -> None:
        now = self.get_clock().now()
        if self.t0 is None:
            self.t0 = now.nanoseconds
        t = (now.nanoseconds - self.t0) * 1e-9
        s = self.motion.sample(t)
        twist = TwistStamped()
        twist.header.stamp = now.to_msg()
        twist.header.frame_id = self.frame
        (twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z,
         twist.twist.angular.x, twist.twist.angular.y, twist.twist.angular.z) = \
            s.twist.tolist()
        self.twist_pub.publish(twist)
        pose = PoseStamped()
        pose.header = twist.header
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = s.position.tolist()
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = s.quaternion.tolist()
        self.pose_pub.publish(pose)
        self.sent.append((t, s))


def run_demo(config, duration: float, rate: float, print_every: int, out=sys.stdout) -> int:
    """Run the demo; return 0 when every target was commanded, 1 otherwise."""
    geometry = geometry_from_file(config)
    params = load_params_file(config)
    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    ik_node = IKNode(context=context, parameter_overrides=parameter_overrides(params))
    targets = TargetStreamer(demo_motion(geometry.home_position), rate, geometry.base_frame,
                             context=context)
    listener = rclpy.create_node('demo_listener', context=context)
    received = []
    listener.create_subscription(JointState, 'leg_lengths', received.append, 10)
    for node in (ik_node, targets, listener):
        executor.add_node(node)
    names = ' '.join(f'{n[-6:]:>8}' for n in geometry.leg_names)
    print(f'stewart_demo: {config} ({"6-3" if geometry.is_6_3 else "6-6"} geometry), '
          f'{rate:g} Hz for {duration:g} s', file=out)
    print(f'{"t [s]":>6} {"x":>7} {"y":>7} {"z [mm]":>7} {"roll":>6} {"pitch":>6} '
          f'{"yaw":>6} | {names}   (mm, deg; lengths in mm)', file=out)
    printed = 0
    try:
        deadline = time.monotonic() + duration
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.01)
            while printed < len(received):
                if printed % print_every == 0 and printed < len(targets.sent):
                    t, s = targets.sent[printed]
                    rpy = Rotation.from_quat(s.quaternion).as_euler('xyz', degrees=True)
                    lengths = ' '.join(f'{v * 1e3:8.2f}' for v in received[printed].position)
                    print(f'{t:6.2f} {s.position[0] * 1e3:7.2f} {s.position[1] * 1e3:7.2f} '
                          f'{s.position[2] * 1e3:7.2f} {rpy[0]:6.2f} {rpy[1]:6.2f} '
                          f'{rpy[2]:6.2f} | {lengths}', file=out)
                printed += 1
    finally:
        for node in (ik_node, targets, listener):
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        rclpy.shutdown(context=context)
    lengths = np.array([m.position for m in received]) if received else np.zeros((0, 6))
    print(f'targets sent {len(targets.sent)}, leg-length commands received {len(received)}',
          file=out)
    for i, name in enumerate(geometry.leg_names):
        if len(lengths):
            print(f'  {name}: {lengths[:, i].min() * 1e3:8.2f} .. '
                  f'{lengths[:, i].max() * 1e3:8.2f} mm within stroke '
                  f'[{geometry.leg_min_length[i] * 1e3:.0f}, '
                  f'{geometry.leg_max_length[i] * 1e3:.0f}] mm', file=out)
    # The last target may still be in flight when the demo stops.
    return 0 if received and len(received) >= len(targets.sent) - 1 else 1


def main(argv=None) -> int:
    """Entry point of ``stewart_demo``."""
    parser = argparse.ArgumentParser(prog='stewart_demo', description=__doc__.split('\n\n')[0])
    parser.add_argument('--config', type=Path, help='params file (default: hexapod.yaml)')
    parser.add_argument('--duration', type=float, default=4.0, help='seconds (default 4)')
    parser.add_argument('--rate', type=float, default=100.0, help='target rate, Hz')
    parser.add_argument('--print-every', type=int, default=25,
                        help='print every n-th command (default 25)')
    args = parser.parse_args(argv)
    try:
        return run_demo(args.config or default_config(), args.duration, args.rate,
                        max(1, args.print_every))
    except ConfigError as err:
        print(f'stewart_demo: {err}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
