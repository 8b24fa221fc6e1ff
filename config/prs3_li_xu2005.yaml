# General 3-PRS parallel mechanism of Li & Xu, Robotica 23 (2005) 219-229, Table I, in SI units.
# The rail angle is the 30 degrees of the paper's simulations (Figs. 3 and 5); the strokes
# cover heights 0.40-0.52 m with tilts up to 0.35 rad about x and y (which includes the
# paper's forward kinematics example and both simulated paths). The printed g = 0.98 m/s^2 is
# read as 9.8. The platform is a uniform disc of radius b: I = m_p diag(b^2/4, b^2/4, b^2/2).
/**:
  ros__parameters:
    mechanism: 3prs
    base_frame: base
    platform_frame: platform
    leg_names: [leg_1, leg_2, leg_3]
    base_radius: 0.4          # a, m
    platform_radius: 0.2      # b, m
    leg_length: 0.55          # l, m
    rail_angle: 0.5235987755982988   # alpha = 30 degrees, rad
    slider_min: [-0.2, -0.2, -0.2]   # d_i from A_i along the rail (rising inward), m
    slider_max: [0.15, 0.15, 0.15]
    platform_mass: 1.0        # m_p, kg
    slider_mass: 0.2          # m_s, kg
    leg_mass: 0.2             # m_l, kg
    platform_inertia: [0.01, 0.0, 0.0,
                       0.0, 0.01, 0.0,
                       0.0, 0.0, 0.02]
    gravity: [0.0, 0.0, -9.8]
    # x, y, z (m), qx, qy, qz, qw: the paper's simulation start z0 = 460 mm, level.
    home_pose: [0.0, 0.0, 0.46, 0.0, 0.0, 0.0, 1.0]
