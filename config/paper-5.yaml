# uavinspect scenario. Schema: docs/config.md. Units: metres, seconds.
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
  rule: radius                          # radius | paper-half-square | camera
  r: 10.0                               # > 0 [m] (radius) or [m^2] (paper-half-square)
  camera:                               # the camera rule's camera (docs/config.md)
    d_min: 1.0                          # >= 0 [m] nearest range to q
    d_max: 25.0                         # > d_min [m] farthest range
    max_incidence_deg: 60.0             # (0, 90] view ray to normal
    fov_h_deg: 71.6                     # (0, 180) horizontal field of view
    fov_v_deg: 56.8                     # (0, 180) vertical field of view
    occlusion_tolerance: 0.25           # >= 0 [m] sight line stops short of q
    gimbal_pitch_min_deg: -35.0         # [-90, 90] below the horizontal
    gimbal_pitch_max_deg: 90.0          # [min, 90]
control:                                # eqs. (15), (18)-(20)
  law: complete                         # paper-literal | paper-normalised | complete | greedy | centralised-tour
  kp: 0.32                              # > 0
  kd: 0.86                              # > 0
  mu_o: 1000.0                          # >= 0, eq. (19)
  d_o: 12.0                             # > 0 [m], eqs. (19)-(20)
limits:
  v_max: 15.0                           # > 0 [m/s]
  a_max: 10.0                           # > 0 [m/s^2]
  clearance_margin: 3.0                 # >= 0 [m] to the object's surface
  separation: 3.0                       # >= 0 [m] between two UAVs
  yaw_rate_max: 45.0                    # (0, 3600] [deg/s] autopilot
complete:                               # complete law and its baselines
  stall_speed: 0.5                      # > 0 [m/s] stuck: slower than this
  stall_time: 2.0                       # > 0 [s] ... without progress this long
  plan_buffer: 2.0                      # >= 0 [m] paths: margin + this
  guard_buffer: 0.5                     # >= 0 [m] safety filter floor
  brake_fraction: 0.8                   # (0, 1] of a_max for braking
  claim_weight: 0.5                     # [0, 10] empty-cell goal choice
  replan_period: 0.5                    # > 0 [s]
exchange:                               # positions asked of the peers
  positions: adaptive-radius            # adaptive-radius | flower
  filter: box                           # box | balls (the flower rule's reader filter)
uavs:
  count: 5                              # 1 to 256
  start:                                # [m] inside Q, outside W (Section VI-B)
    - [10, 20, 15]
    - [30, 9, 14]
    - [40, 17, 10]
    - [15, 30, 5]
    - [25, 20, 10]
  # random: {seed: 1, box: {min: [0, 0, 0], max: [50, 40, 20]}, min_separation: 2.0}
simulation:
  dt: 0.01                              # (0, 1] [s]
  time_limit: 300.0                     # > 0 [s] simulated
  cost_period: 0.5                      # > 0 [s] H of eq. (9) recorded this often (goal-layer laws)
