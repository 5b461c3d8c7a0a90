# The building scan of Debian's libcgal-demo (data/points_3/building.ply, 100,000 points, about
# 16 x 55 x 18 m), scaled x3 (about 47 x 164 x 54 m) and reconstructed with the core's
# advancing-front reconstruction from a 1000-point subsample (~3000 targets). Run
# scripts/fetch-structures first. Schema: docs/config.md.
region: {min: [0, 0, 0], max: [200, 200, 80]}
object: {point_cloud: ../data/building.ply, scale: 3.0, center_in_region: true, max_points: 1000}
control: {law: complete}
uavs:
  start: [[10, 20, 15], [30, 9, 14], [40, 17, 10], [15, 30, 5], [25, 20, 10]]
simulation: {dt: 0.05, time_limit: 400}
