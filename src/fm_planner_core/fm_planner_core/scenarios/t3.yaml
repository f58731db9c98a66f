# Paper physical task T3 (Table 4); obstacle sizes assumed as in t1.yaml.
name: t3
description: "Physical task T3 (QAV250, OptiTrack room): obstacles close along the goal direction"
start: [-0.5, 1.0, 0.6]
goal: [0.5, 6.3, 0.6]
bounds: {x: [-3.0, 5.0], y: [-1.0, 9.0], z: [0.0, 5.0]}
obstacles:
  - {id: o1, center: [0.0, 2.3, 0.6], size: [0.5, 0.5, 1.2]}
  - {id: o2, center: [-0.5, 3.3, 0.6], size: [0.5, 0.5, 1.2]}
  - {id: o3, center: [2.5, 4.2, 0.6], size: [0.5, 0.5, 1.2]}
  - {id: o4, center: [0.0, 5.0, 0.6], size: [0.5, 0.5, 1.2]}
paper: {table: 4, act: 20, success: true, rt: 9.4}
