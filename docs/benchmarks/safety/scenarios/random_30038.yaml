name: random_30038
description: seeded random scenario, 4 obstacles
start:
- -0.58
- 6.29
- 0.5
goal:
- 0.29
- -5.78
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
  - -0.5
  - 2.88
  - 0.58
  size:
  - 1.16
  - 1.16
  - 1.16
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.7
  - -0.79
  - 0.34
  size:
  - 0.68
  - 0.68
  - 0.68
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.15
  - -4.47
  - 0.295
  size:
  - 0.59
  - 0.59
  - 0.59
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.2
  - -3.54
  - 0.37
  size:
  - 0.74
  - 0.74
  - 0.74
seed: 30038
