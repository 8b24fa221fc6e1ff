# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""PNG plots of a closed-loop run (matplotlib, no display needed)."""

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation


def _pyplot():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _rpy(rows):
    return Rotation.from_quat(np.asarray(rows)[:, 4:8]).as_euler('xyz', degrees=True)


def _actuator_plot(plt, report, t, values, ylabel, title, path, limits=None, marked=None):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, name in enumerate(report.actuator_names):
        line, = ax.plot(t - t[0], values[:, i], label=name)
        if limits is not None:
            for bound in limits[i]:
                ax.axhline(bound, color=line.get_color(), ls=':', lw=0.8)
        if marked is not None and marked[:, i].any():
            ax.plot((t - t[0])[marked[:, i]], values[marked[:, i], i], 'x',
                    color=line.get_color(), ms=4)
    ax.set_xlabel('t [s]')
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8, ncol=len(report.actuator_names))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _command_plot(plt, report, rows, path):
    """Commanded actuator positions, rates and accelerations of move mode, with the limits."""
    n, c = len(report.actuator_names), report.commands
    t = rows[:, 0] - rows[0, 0]
    rates = rows[:, 1 + n:]
    acc = np.gradient(rates, rows[:, 0], axis=0)
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for values, ax, label, limit in ((rows[:, 1:1 + n] * 1e3, axes[0], 'position [mm]', None),
                                     (rates * 1e3, axes[1], 'rate [mm/s]', c.speed_limit),
                                     (acc * 1e3, axes[2], 'acceleration [mm/s^2]',
                                      c.acceleration_limit)):
        for i, name in enumerate(report.actuator_names):
            ax.plot(t, values[:, i], '.', ms=1.5, label=name)
        if limit is not None:
            for bound in (-limit * 1e3, limit * 1e3):
                ax.axhline(bound, color='k', ls=':', lw=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, ncol=n, markerscale=6)
    axes[0].set_title('ik_node move mode: commanded actuator profiles (dotted: the limits)')
    axes[2].set_xlabel('t [s] (while moving)')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_report(report, folder) -> list:
    """Write pose tracking, actuator positions and forces plots; return their paths."""
    plt = _pyplot()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    ref = np.asarray(report.series['reference'])
    est = np.asarray(report.series['estimated'])
    if len(ref) and len(est):
        t0 = ref[0, 0]
        fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
        names = ('x [mm]', 'y [mm]', 'z [mm]', 'roll [deg]', 'pitch [deg]', 'yaw [deg]')
        ref_v = np.c_[ref[:, 1:4] * 1e3, _rpy(ref)]
        est_v = np.c_[est[:, 1:4] * 1e3, _rpy(est)]
        for k, ax in enumerate(axes.ravel()):
            ax.plot(ref[:, 0] - t0, ref_v[:, k], label='reference', lw=2, alpha=0.6)
            ax.plot(est[:, 0] - t0, est_v[:, k], '--', label='estimated (fk_node)', lw=1)
            ax.set_ylabel(names[k])
            ax.grid(alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel('t [s]')
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(f'{report.mechanism}: reference vs estimated pose (position error RMS '
                     f'{report.position_error_rms * 1e3:.3f} mm)')
        fig.tight_layout()
        paths.append(folder / 'pose_tracking.png')
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
    js = np.asarray(report.series['joint_states'])
    if len(js):
        n = len(report.actuator_names)
        rate = report.series.get('rate_limit')
        marked = None if rate is None else np.abs(js[:, 1 + n:]) >= rate * (1 - 1e-9)
        paths.append(_actuator_plot(
            plt, report, js[:, 0], js[:, 1:1 + n] * 1e3, 'actuator position [mm]',
            'measured actuator positions, their strokes (dotted), x: at the rate limit',
            folder / 'actuators.png', limits=np.asarray(report.actuator_limits) * 1e3,
            marked=marked))
    commands = np.asarray(report.series.get('commands') or [])
    if len(commands) and report.commands is not None:
        paths.append(_command_plot(plt, report, commands, folder / 'commands.png'))
    forces = np.asarray(report.series['forces'])
    if len(forces):
        paths.append(_actuator_plot(
            plt, report, forces[:, 0], forces[:, 1:], 'feed-forward force [N] (> 0 extends)',
            'dynamics_node: actuator forces along the desired trajectory',
            folder / 'forces.png'))
    return [str(p) for p in paths]
