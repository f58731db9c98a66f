name: random_30029
description: seeded random scenario, 4 obstacles
start:
- 1.83
- 6.17
- 0.5
goal:
- 2.27
- -3.5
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
  - -4.74
  - 0.49
  size:
  - 0.98
  - 0.98
  - 0.98
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.16
  - -1.55
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.9
  - -1.32
  - 0.3
  size:
  - 0.6
  - 0.6
  - 0.6
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.8
  - -0.72
  - 0.305
  size:
  - 0.61
  - 0.61
  - 0.61
seed: 30029
