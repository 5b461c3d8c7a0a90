# The Stanford bunny of Debian's glmark2-data (bunny.obj, turned z-up into data/bunny.xyz by
# scripts/fetch-structures), scaled x30 (about 60 x 47 x 60 m) and reconstructed with the core's
# advancing-front reconstruction from a 1000-point subsample. Schema: docs/config.md.
region: {min: [0, 0, 0], max: [140, 140, 90]}
object: {point_cloud: ../data/bunny.xyz, scale: 30.0, center_in_region: true, max_points: 1000}
control: {law: complete}
uavs:
  start: [[10, 20, 15], [30, 9, 14], [40, 17, 10], [15, 30, 5], [25, 20, 10]]
simulation: {dt: 0.05, time_limit: 400}
