# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The Gough-Stewart hexapod: general 6-6 geometry and the 6-3 class.

Module map:

* :mod:`.geometry`, :mod:`.params`: frozen validated geometry, parameter schema, files;
* :mod:`.ik`: inverse kinematics (single pose, numpy, batched), Jacobian, limits;
* :mod:`.mass_properties`: masses and inertias of the platform and the legs;
* :mod:`.fk`: forward kinematics (6-3 closed form, Newton, certificate, tracker backend);
* :mod:`.dynamics`: inverse dynamics (massive-leg Lagrangian, energy balance);
* :mod:`.mechanism`: the adapter the rest of the suite talks to.
"""
