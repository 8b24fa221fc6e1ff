# A symmetric hexapod of laboratory size: base joints on a 0.40 m circle, platform joints on a
# 0.25 m circle, 200 mm actuator stroke, 40 degree cone limits at the joints.
# Shared by every node of the suite (ik_node, fk_node, dynamics_node) and by the CLI.
/**:
  ros__parameters:
    mechanism: stewart
    base_frame: base
    platform_frame: platform
    leg_names: [leg_1, leg_2, leg_3, leg_4, leg_5, leg_6]
    # b_1..b_6 in the base frame, m (pairs at 0, 120, 240 degrees, +-12 degrees apart).
    base_joints: [0.391259, -0.083165, 0.0,
                  0.391259, 0.083165, 0.0,
                  -0.123607, 0.380423, 0.0,
                  -0.267652, 0.297258, 0.0,
                  -0.267652, -0.297258, 0.0,
                  -0.123607, -0.380423, 0.0]
    # a_1..a_6 in the platform frame, m (pairs at 60, 180, 300 degrees, +-8 degrees apart).
    platform_joints: [0.153915, -0.197003, 0.0,
                      0.153915, 0.197003, 0.0,
                      0.093652, 0.231796, 0.0,
                      -0.247567, 0.034793, 0.0,
                      -0.247567, -0.034793, 0.0,
                      0.093652, -0.231796, 0.0]
    leg_min_length: [0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
    leg_max_length: [0.70, 0.70, 0.70, 0.70, 0.70, 0.70]
    base_joint_max_angle: 0.6981317     # 40 degrees
    platform_joint_max_angle: 0.6981317  # 40 degrees
    # x, y, z (m), qx, qy, qz, qw: every leg at 0.6097 m, mid-stroke.
    home_pose: [0.0, 0.0, 0.55, 0.0, 0.0, 0.0, 1.0]
    # --- Mass properties (dynamics_node, stewart dynamics) -------------------------------
    # Platform with payload: 10 kg, centre of mass 5 cm above the platform origin, inertia
    # about the CoM in platform axes (row-major, kg m^2). Gravity in the base frame, m/s^2.
    platform_mass: 10.0
    platform_com: [0.0, 0.0, 0.05]
    platform_inertia: [0.16, 0.0, 0.0,
                       0.0, 0.16, 0.0,
                       0.0, 0.0, 0.31]
    gravity: [0.0, 0.0, -9.80665]
    # Each leg: a stationary cylinder of length 2d from the base joint and a moving rod of
    # length eta ending at the platform joint (both uniform); 2d + eta >= leg_max_length.
    leg_cylinder_mass: [1.5, 1.5, 1.5, 1.5, 1.5, 1.5]
    leg_cylinder_length: [0.45, 0.45, 0.45, 0.45, 0.45, 0.45]
    leg_rod_mass: [0.8, 0.8, 0.8, 0.8, 0.8, 0.8]
    leg_rod_length: [0.35, 0.35, 0.35, 0.35, 0.35, 0.35]
    # Point of the external wrench in the platform frame, m; force limit of each leg, N.
    tool_point: [0.0, 0.0, 0.1]
    leg_force_limit: [2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0]
