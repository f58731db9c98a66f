name: random_30021
description: seeded random scenario, 8 obstacles
start:
- 1.05
- 5.78
- 0.5
goal:
- -1.4
- -5.07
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
  - -1.87
  - 2.78
  - 0.555
  size:
  - 1.11
  - 1.11
  - 1.11
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.0
  - 1.09
  - 0.415
  size:
  - 0.83
  - 0.83
  - 0.83
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.88
  - 0.18
  - 0.585
  size:
  - 1.17
  - 1.17
  - 1.17
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.08
  - 5.26
  - 0.4
  size:
  - 0.8
  - 0.8
  - 0.8
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.6
  - 3.01
  - 0.375
  size:
  - 0.75
  - 0.75
  - 0.75
- id: o6
  label: box
  confidence: 1.0
  center:
  - -1.16
  - 1.57
  - 0.375
  size:
  - 0.75
  - 0.75
  - 0.75
- id: o7
  label: box
  confidence: 1.0
  center:
  - 0.32
  - -4.91
  - 0.525
  size:
  - 1.05
  - 1.05
  - 1.05
- id: o8
  label: box
  confidence: 1.0
  center:
  - 1.12
  - -2.89
  - 0.415
  size:
  - 0.83
  - 0.83
  - 0.83
seed: 30021
