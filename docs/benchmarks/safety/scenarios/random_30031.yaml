name: random_30031
description: seeded random scenario, 3 obstacles
start:
- 1.74
- 6.48
- 0.5
goal:
- -0.63
- -5.52
- 0.5
bounds:
  x:
  - -3.0
  - 3.0
  y:
  - -8.0
  - 8.0
  z:
  - 0.0
  - 3.0
obstacles:
- id: o1
  label: box
  confidence: 1.0
  center:
  - -2.58
  - -0.61
  - 0.38
  size:
  - 0.76
  - 0.76
  - 0.76
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.15
  - 5.54
  - 0.305
  size:
  - 0.61
  - 0.61
  - 0.61
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.66
  - -3.05
  - 0.38
  size:
  - 0.76
  - 0.76
  - 0.76
seed: 30031
