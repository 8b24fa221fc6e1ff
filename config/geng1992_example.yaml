# The 6-3 numerical example of Geng, Haynes, Lee and Carroll (1992), section 3.4, converted
# from cm to m. Legs 1-2 meet at R, 3-4 at S, 5-6 at T on an equilateral platform of side
# 0.346410 m; the base points are not coplanar (b_1, b_2 are 0.10 m higher).
# With the home pose below, the leg lengths are the paper's
# L = 0.313048, 0.362831, 0.339809, 0.455407, 0.474476, 0.315523 m.
/**:
  ros__parameters:
    mechanism: stewart
    base_frame: base
    platform_frame: platform
    leg_names: [leg_1, leg_2, leg_3, leg_4, leg_5, leg_6]
    base_joints: [0.295442, 0.052094, 0.10,
                  -0.102606, 0.281908, 0.10,
                  -0.192836, 0.229813, 0.0,
                  -0.192836, -0.229813, 0.0,
                  -0.102606, -0.281908, 0.0,
                  0.295442, -0.052094, 0.0]
    # R = a_1 = a_2, S = a_3 = a_4, T = a_5 = a_6, on a circle of radius 0.2 m.
    platform_joints: [0.1, 0.17320508, 0.0,
                      0.1, 0.17320508, 0.0,
                      -0.2, 0.0, 0.0,
                      -0.2, 0.0, 0.0,
                      0.1, -0.17320508, 0.0,
                      0.1, -0.17320508, 0.0]
    leg_min_length: [0.25, 0.25, 0.25, 0.25, 0.25, 0.25]
    leg_max_length: [0.55, 0.55, 0.55, 0.55, 0.55, 0.55]
    home_pose: [0.1, 0.1, 0.3, 0.0, 0.0, 0.0, 1.0]
    # --- Mass properties (dynamics_node, stewart dynamics) -------------------------------
    # The paper gives no masses; these are illustrative. A 2 kg triangular platform (inertia
    # about the CoM in platform axes, row-major, kg m^2); gravity in the base frame, m/s^2.
    platform_mass: 2.0
    platform_com: [0.0, 0.0, 0.02]
    platform_inertia: [0.02, 0.0, 0.0,
                       0.0, 0.02, 0.0,
                       0.0, 0.0, 0.04]
    gravity: [0.0, 0.0, -9.80665]
    # The stroke (0.25 m to 0.55 m) is longer than any telescope whose cylinder and rod both
    # fit inside the shortest leg (2d + eta >= 0.55 m with 2d, eta <= 0.25 m), so the legs are
    # modelled massless here; the lengths are then unused.
    leg_cylinder_mass: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    leg_cylinder_length: [0.25, 0.25, 0.25, 0.25, 0.25, 0.25]
    leg_rod_mass: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    leg_rod_length: [0.25, 0.25, 0.25, 0.25, 0.25, 0.25]
    tool_point: [0.0, 0.0, 0.0]
    leg_force_limit: [500.0, 500.0, 500.0, 500.0, 500.0, 500.0]
