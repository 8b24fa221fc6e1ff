# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every assembly mode of three points on three circles at fixed mutual distances.

The forward kinematics of the 6-3 hexapod (the platform points R, S, T on their leg-pair
circles, Geng et al. 1992) and of the 3-PRS (the spherical joints on the circles the legs
sweep about their sliders, Li and Xu 2005) are this one problem. Module map:

* :mod:`.polynomial`: the side forms and the degree-16 eliminant;
* :mod:`.roots`: its roots as circle angles, grouped where they cluster;
* :mod:`.modes`: back-substitution, Newton in the three angles, Newton-Kantorovich radii;
* :mod:`.search`: the search over the roots that decides what is one mode.
"""
