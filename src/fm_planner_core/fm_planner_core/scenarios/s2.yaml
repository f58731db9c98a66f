# Paper scenario S2 (Table 1, "3 obstacles").
name: s2
description: "Paper S2: three obstacles, goal in the far corner"
start: [0.0, 6.0, 0.5]
goal: [-2.5, -7.0, 0.5]
bounds: {x: [-3.0, 3.0], y: [-8.0, 8.0], z: [0.0, 3.0]}
obstacles:
  - {id: o1, center: [0.0, -1.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o2, center: [0.0, -5.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o3, center: [-2.5, -3.5, 0.5], size: [1.0, 1.0, 1.0]}
paper: {table: 1, obstacles: 3, llama_sr: 1.0, llama_act: 90, llama_pl: 16.1, llama_ess: 1.111,
        astar_sr: 1.0, astar_act: 87, astar_pl: 15.6, rrt_sr: 0.9, rrt_pl: 15.0, greedy_sr: 1.0}
