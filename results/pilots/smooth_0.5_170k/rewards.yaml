# The three reward functions of thesis Table 4.1. Values the thesis states are
# marked "thesis"; the others it leaves open, and each says where it comes from.

goal_radius: 0.3          # eta_D (m): within it the goal counts as reached. Thesis leaves it open;
                          # 0.3 m is the goal distance of the TD3 Velodyne navigation code the thesis builds on.
min_goal_distance: 0.5    # d in r_Gd = G/d "cannot be zero" (thesis §3.3): it is floored here (m).

sparse:                   # eq. 11
  goal: 200.0             # r_g: open in eq. 11; the thesis's value for the dense reward (Table 4.1). It must beat
                          # driving in circles: at v = 1 m/s, v - |w| earns 1 per step, worth 1 / (1 - gamma) = 100
                          # for ever (a time limit is no terminal), so r_g = 100 made loitering as good as the goal
                          # (SAC-sparse seed 0 learned exactly that: 7/64 goals, mostly timeouts)
  collision: -100.0       # r_c: open; the thesis's dense value, -100 as in the TD3 Velodyne navigation code
  linear: 1.0             # v - |w| otherwise (thesis: coefficients 1 and 1)
  angular: 1.0

slam:                     # eq. 12-14: r_Gd + r_l + r_v, with eq. 11's terminal rewards
  goal: 200.0
  collision: -100.0
  gain: 1.0               # r_Gd = gain * G / max(d, min_goal_distance), G in m^2 of newly known cells
                          # (resolution-free); 1 makes a typical early scan (~1 m^2 at 5 m) worth ~0.2
  laser: 0.5              # r_l = -laser * max(0, 1 - min_range / laser_range): the TD3 code's r3/2
  laser_range: 1.0        # m
  linear: 0.5             # r_v = linear * v - angular * |w|: the TD3 code's v/2 - |w|/2
  angular: 0.5

dense:                    # Table 4.1, row 3
  goal: 200.0             # thesis
  collision: -100.0       # thesis
  progress: 100.0         # r_dist = progress * (d_{t-1} - d_t) / d_total (eq. 15): a full approach earns 100,
                          # half the goal reward, so reaching the goal still dominates
  smooth: 0.5             # pilot: ten times the shipped value
  linear: 0.1             # r_vel = linear * (v - eta_a * |w|) (eq. 16)
  eta_a: 0.5              # eta_a of eq. 16: open; 0.5 as the TD3 code weighs |w|
  laser: 0.5              # r_laser as slam's r_l
  laser_range: 1.0
  map: 0.2                # r_map = map * G / max(d, min_goal_distance), as slam's r_Gd at a fifth of its weight
