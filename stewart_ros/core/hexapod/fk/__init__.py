# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Forward kinematics of the hexapod.

* :mod:`.closed_form`: every assembly mode of a 6-3 platform (Geng et al. 1992, section 3);
* :mod:`.newton`: damped Newton on SO(3) for any geometry;
* :mod:`.certificate`: Newton-Kantorovich uniqueness of a solution near a pose;
* :mod:`.backend`: the candidate solver of the assembly-mode tracker.
"""
