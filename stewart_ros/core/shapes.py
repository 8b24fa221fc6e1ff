# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Type aliases that carry shape and meaning (all SI: m, rad, s)."""

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Vector3 = FloatArray        # shape (3,), m or m/s or rad/s depending on context
Quaternion = FloatArray     # shape (4,), x, y, z, w; unit norm
Rotation3 = FloatArray      # shape (3, 3), R_BP: platform axes expressed in the base frame
Twist = FloatArray          # shape (6,), (v_BPo_B, w_BP_B): origin velocity, angular velocity
LegLengths = FloatArray     # shape (6,), m
LegRates = FloatArray       # shape (6,), m/s
JointPoints = FloatArray    # shape (6, 3), m
Jacobian = FloatArray       # shape (6, 6), maps a twist to leg rates
