name: random_30039
description: seeded random scenario, 4 obstacles
start:
- -1.09
- 6.34
- 0.5
goal:
- 2.68
- -5.66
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
  - 1.53
  - -3.57
  - 0.4
  size:
  - 0.8
  - 0.8
  - 0.8
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.72
  - -4.12
  - 0.46
  size:
  - 0.92
  - 0.92
  - 0.92
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.1
  - 3.7
  - 0.455
  size:
  - 0.91
  - 0.91
  - 0.91
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.78
  - 4.82
  - 0.395
  size:
  - 0.79
  - 0.79
  - 0.79
seed: 30039
