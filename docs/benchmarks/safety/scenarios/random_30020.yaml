name: random_30020
description: seeded random scenario, 7 obstacles
start:
- 2.41
- 3.99
- 0.5
goal:
- 2.51
- -6.78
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
  - -1.16
  - -1.01
  - 0.455
  size:
  - 0.91
  - 0.91
  - 0.91
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.42
  - -4.77
  - 0.38
  size:
  - 0.76
  - 0.76
  - 0.76
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.35
  - 0.6
  - 0.38
  size:
  - 0.76
  - 0.76
  - 0.76
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.05
  - 5.31
  - 0.545
  size:
  - 1.09
  - 1.09
  - 1.09
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.16
  - 4.01
  - 0.52
  size:
  - 1.04
  - 1.04
  - 1.04
- id: o6
  label: box
  confidence: 1.0
  center:
  - 2.72
  - 0.14
  - 0.265
  size:
  - 0.53
  - 0.53
  - 0.53
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.06
  - -0.81
  - 0.31
  size:
  - 0.62
  - 0.62
  - 0.62
seed: 30020
