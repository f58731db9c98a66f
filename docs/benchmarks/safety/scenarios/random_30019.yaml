name: random_30019
description: seeded random scenario, 4 obstacles
start:
- -0.4
- 2.74
- 0.5
goal:
- 2.44
- -6.84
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
  - 2.19
  - -4.23
  - 0.585
  size:
  - 1.17
  - 1.17
  - 1.17
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.06
  - -2.49
  - 0.54
  size:
  - 1.08
  - 1.08
  - 1.08
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.79
  - 0.08
  - 0.285
  size:
  - 0.57
  - 0.57
  - 0.57
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.37
  - -5.49
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
seed: 30019
