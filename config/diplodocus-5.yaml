# Issue 12: a model with thin parts (libcgal-demo's data/meshes/diplodocus.off, 23,982 vertices,
# 47,960 faces: 71,944 targets; a few holes), scaled x100 to about 100 x 93 x 34 m. Run
# scripts/fetch-structures first. Schema: docs/config.md.
region: {min: [0, 0, 0], max: [140, 135, 60]}
object: {mesh: ../data/diplodocus.off, scale: 100.0, center_in_region: true}
control: {law: complete}
uavs:
  start: [[10, 20, 15], [30, 9, 14], [40, 17, 10], [15, 30, 5], [25, 20, 10]]
simulation: {dt: 0.05, time_limit: 400}
