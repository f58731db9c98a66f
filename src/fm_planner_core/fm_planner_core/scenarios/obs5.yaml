# Paper Table 2, "5 obstacles": the 4-obstacle scenario plus (-1.5, 3.5).
name: obs5
description: "Paper 5-obstacle scenario"
start: [0.0, 6.0, 0.5]
goal: [-2.5, -7.0, 0.5]
bounds: {x: [-3.0, 3.0], y: [-8.0, 8.0], z: [0.0, 3.0]}
obstacles:
  - {id: o1, center: [0.0, -1.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o2, center: [0.0, -5.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o3, center: [-2.5, -3.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o4, center: [-2.5, 0.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o5, center: [-1.5, 3.5, 0.5], size: [1.0, 1.0, 1.0]}
paper: {table: 2, obstacles: 5, llama_sr: 0.9, llama_act: 110, llama_pl: 19.7}
