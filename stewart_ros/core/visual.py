# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
What a viewer draws of a mechanism at a pose: outlines, legs and their stroke usage.

Stroke usage is ``(q - q_min) / (q_max - q_min)`` of each actuator; its colour goes from
green at mid-stroke through yellow to red at either limit (and red beyond it).
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Scene:
    """
    Geometry to draw, in the base frame (m).

    :ivar base_outline: closed polygon of the base joints (or rail points), shape (k, 3).
    :ivar platform_outline: closed polygon of the platform joints, shape (m, 3).
    :ivar legs: start and end point of each leg, shape (n, 2, 3).
    :ivar rails: start and end of each rail (3-PRS), shape (n, 2, 3), or empty.
    :ivar usage: stroke usage of each actuator, shape (n,); NaN where unknown.
    """

    base_outline: np.ndarray
    platform_outline: np.ndarray
    legs: np.ndarray
    rails: np.ndarray
    usage: np.ndarray


def usage_colour(usage: float):
    """Return an (r, g, b) colour for a stroke usage: green mid-stroke, red at a limit."""
    if not np.isfinite(usage):
        return 0.5, 0.5, 0.5
    u = min(1.0, abs(2.0 * usage - 1.0))
    return (min(1.0, 2.0 * u), min(1.0, 2.0 * (1.0 - u)), 0.0)


def _closed_by_angle(points):
    centre = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    ring = points[order]
    return np.vstack((ring, ring[:1]))


def _unique(points):
    out = []
    for p in points:
        if not any(np.linalg.norm(p - q) < 1e-9 for q in out):
            out.append(p)
    return np.array(out)


def scene(mechanism, position, quaternion) -> Scene:
    """Build the scene of a mechanism adapter at a pose (unit quaternion)."""
    parts = mechanism.scene_parts(position, quaternion)
    usage = ((parts.actuators - mechanism.actuator_min)
             / (mechanism.actuator_max - mechanism.actuator_min))
    return Scene(_closed_by_angle(_unique(parts.base_points)),
                 _closed_by_angle(_unique(parts.upper)),
                 np.stack((parts.lower, parts.upper), axis=1), parts.rails, usage)
