# Paper scenario S1 (Table 1, "2 obstacles"); obstacles as 1 m cubes (see docs/architecture.md).
name: s1
description: "Paper S1: two obstacles on the start-goal line"
start: [0.0, 6.0, 0.5]
goal: [0.0, -7.0, 0.5]
bounds: {x: [-3.0, 3.0], y: [-8.0, 8.0], z: [0.0, 3.0]}
obstacles:
  - {id: o1, center: [0.0, -1.5, 0.5], size: [1.0, 1.0, 1.0]}
  - {id: o2, center: [0.0, -5.5, 0.5], size: [1.0, 1.0, 1.0]}
paper: {table: 1, obstacles: 2, llama_sr: 1.0, llama_act: 80, llama_pl: 14.3, llama_ess: 1.25,
        astar_sr: 1.0, astar_act: 80, astar_pl: 14.3, rrt_sr: 0.5, rrt_pl: 15.0, greedy_sr: 0.5}
