# Issue 12: the airborne lidar scan of that city block (libcgal-demo's data/meshes/b9.ply,
# 22,300 points), reconstructed from all of its points with the core's advancing front, each
# piece oriented by upward rays (an airborne scan); clearance and "entered object" are measured
# against the block's mesh too (libcgal-demo's b9_mesh.off, the same frame). Run
# scripts/fetch-structures first. Schema: docs/config.md.
region: {min: [0, 0, 0], max: [150, 170, 50]}
object:
  point_cloud: ../data/b9-scan.ply
  center_in_region: true
  max_points: 22300
  sensor_side: above
  reference_mesh: ../data/b9-mesh.off
control: {law: complete}
uavs:
  start: [[10, 20, 15], [30, 9, 14], [40, 17, 10], [15, 30, 5], [25, 20, 10]]
simulation: {dt: 0.05, time_limit: 400}
