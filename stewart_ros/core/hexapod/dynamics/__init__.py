# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse dynamics of the hexapod.

* :mod:`.legs`: batched leg kinematics and leg forces shared by the models;
* :mod:`.lagrange`: the massive-leg Lagrangian after Geng et al. (1992), section 2;
* :mod:`.energy_balance`: the energy balance with a tool force (Alyushin and Elenev 2010);
* :mod:`.single_sample`: both models for one sample on Python floats;
* :mod:`.reference`: a numerically differentiated Lagrangian for the tests;
* :mod:`.models`: the models by name, as the dynamics facade builds them.
"""
