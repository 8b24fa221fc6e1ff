# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The motion layer: work and tool frames, Cartesian soft limits and smooth moves.

* :mod:`.frames`, :mod:`.cartesian_limits`, :mod:`.params`: frames, soft limits, parameters;
* :mod:`.moves`: the motion generator a node steps at its command rate;
* :mod:`.plans`, :mod:`.ruckig_sampling`: Ruckig plans and their vectorised sampling;
* :mod:`.check`: the pre-check of a whole move; :mod:`.setpoints`: what a cycle commands;
* :mod:`.spaces`: the coordinates a move is planned in (given by each mechanism).
"""
