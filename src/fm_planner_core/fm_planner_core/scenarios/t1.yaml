# Paper physical task T1 (Table 4): 8 x 10 x 5 m room, z = 0.6 m. The paper gives no
# obstacle sizes; we assume 0.5 x 0.5 x 1.2 m boxes standing on the floor.
name: t1
description: "Physical task T1 (QAV250, OptiTrack room)"
start: [0.5, 1.0, 0.6]
goal: [0.5, 6.3, 0.6]
bounds: {x: [-3.0, 5.0], y: [-1.0, 9.0], z: [0.0, 5.0]}
obstacles:
  - {id: o1, center: [0.5, 2.3, 0.6], size: [0.5, 0.5, 1.2]}
  - {id: o2, center: [-1.2, 3.3, 0.6], size: [0.5, 0.5, 1.2]}
  - {id: o3, center: [2.5, 4.2, 0.6], size: [0.5, 0.5, 1.2]}
  - {id: o4, center: [0.5, 4.4, 0.6], size: [0.5, 0.5, 1.2]}
paper: {table: 4, act: 25, success: true, rt: 9.6}
