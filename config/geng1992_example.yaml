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
