# uavinspect scenario: the paper's experiment (Section VI) with 3 UAVs. Schema: docs/config.md.
# Units: metres, seconds. Run with tools/uavinspect-sim, plot with tools/uavinspect-plot;
# scripts/figures runs every paper-N-*.yaml and draws docs/figures.md's figures.
# Law: paper-normalised, eq. (15) without M_V: u = k_p (C_V - p) - k_d v (docs/config.md).
# Start positions: the first three of the paper's five (Section VI-B, p_1^0 to p_3^0). The paper
# does not give its 3-UAV starts; these keep the team in the same corner of Q, so the 3/5/7
# comparison (Figs. 5, 6) changes only the number of UAVs (docs/figures.md).
region:                                 # Q, an axis-aligned box [m] (Section VI-A)
  min: [0, 0, 0]
  max: [180, 180, 40]
object:                                 # exactly one of builtin / mesh / point_cloud
  builtin: paper-standin                # 156 x 78 x 26 m box, 132 targets
  # mesh: path/to/file.obj              # OFF/OBJ/PLY/STL, relative to this file
  # point_cloud: path/to/file.xyz       # XYZ or PLY
  scale: 1.0                            # > 0, about the origin
  offset: [0, 0, 0]                     # [m], added after scale and centring
  center_in_region: false               # x-y centre to Q's centre, base on Q's floor
  max_points: 20000                     # point clouds: subsample beyond this
targets:
  projection_offset: 12.0               # [m] qbar = q + offset n (Sec. V-B)
density:                                # eq. (12)
  alpha: 1.0                            # > 0
  beta: 0.0075                          # > 0 [1/m^2]
  exclude_object: false                 # integrate over Q - W (7c)
inspection:                             # eq. (13)
  rule: radius                          # radius | paper-half-square
  r: 10.0                               # > 0 [m] (radius) or [m^2] (paper-half-square)
control:                                # eqs. (15), (18)-(20)
  law: paper-normalised                 # see docs/config.md for the laws
  kp: 0.32                              # > 0
  kd: 0.86                              # > 0
  mu_o: 1000.0                          # >= 0, eq. (19)
  d_o: 12.0                             # > 0 [m], eqs. (19)-(20)
limits:
  v_max: 15.0                           # > 0 [m/s]
  a_max: 10.0                           # > 0 [m/s^2]
  clearance_margin: 3.0                 # >= 0 [m] to the object's surface
  separation: 3.0                       # >= 0 [m] between two UAVs
# complete: the complete law's parameters keep their defaults (docs/config.md)
uavs:
  count: 3                              # 1 to 256
  start:                                # [m] inside Q, outside W (Section VI-B)
    - [10, 20, 15]
    - [30, 9, 14]
    - [40, 17, 10]
  # random: {seed: 1, box: {min: [0, 0, 0], max: [50, 40, 20]}, min_separation: 2.0}
simulation:
  dt: 0.01                              # (0, 1] [s]
  time_limit: 300.0                     # > 0 [s] simulated
