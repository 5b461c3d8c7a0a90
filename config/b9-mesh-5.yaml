# Issue 12: an open mesh of a city block with courtyards (libcgal-demo's data/meshes/b9_mesh.off,
# 5,951 vertices, 10,174 faces: 16,125 targets; about 91 x 112 x 24 m), as given. Run
# scripts/fetch-structures first. Schema: docs/config.md.
region: {min: [0, 0, 0], max: [150, 170, 50]}
object: {mesh: ../data/b9-mesh.off, center_in_region: true}
control: {law: complete}
uavs:
  start: [[10, 20, 15], [30, 9, 14], [40, 17, 10], [15, 30, 5], [25, 20, 10]]
simulation: {dt: 0.05, time_limit: 400}
