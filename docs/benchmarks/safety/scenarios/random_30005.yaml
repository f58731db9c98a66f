name: random_30005
description: seeded random scenario, 5 obstacles
start:
- 1.49
- 4.34
- 0.5
goal:
- 1.67
- -3.72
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
  - -0.45
  - -0.39
  - 0.595
  size:
  - 1.19
  - 1.19
  - 1.19
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.65
  - 3.14
  - 0.51
  size:
  - 1.02
  - 1.02
  - 1.02
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.68
  - -1.93
  - 0.485
  size:
  - 0.97
  - 0.97
  - 0.97
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.15
  - -5.61
  - 0.315
  size:
  - 0.63
  - 0.63
  - 0.63
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.97
  - -0.83
  - 0.57
  size:
  - 1.14
  - 1.14
  - 1.14
seed: 30005
