name: random_30043
description: seeded random scenario, 2 obstacles
start:
- -0.44
- 6.01
- 0.5
goal:
- -1.01
- -4.8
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
  - 1.51
  - -0.75
  - 0.37
  size:
  - 0.74
  - 0.74
  - 0.74
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.07
  - 0.28
  - 0.445
  size:
  - 0.89
  - 0.89
  - 0.89
seed: 30043
