# About 10^4 targets for the viewer's measurements (docs/viewer.md): config/bunny-5.yaml with the
# bunny reconstructed from 3950 of its points (10 092 targets) and a 30 s mission.
# Needs scripts/fetch-structures (data/bunny.xyz).
region: {min: [0, 0, 0], max: [140, 140, 90]}
object: {point_cloud: ../data/bunny.xyz, scale: 30.0, center_in_region: true, max_points: 3950}
control: {law: complete}
uavs:
  start: [[10, 20, 15], [30, 9, 14], [40, 17, 10], [15, 30, 5], [25, 20, 10]]
simulation: {dt: 0.05, time_limit: 30}
