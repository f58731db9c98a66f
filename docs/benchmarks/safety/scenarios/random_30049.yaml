name: random_30049
description: seeded random scenario, 3 obstacles
start:
- 1.95
- 7.08
- 0.5
goal:
- 0.78
- -5.44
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
  - 1.05
  - -1.12
  - 0.335
  size:
  - 0.67
  - 0.67
  - 0.67
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.66
  - 3.53
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.85
  - -4.18
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
seed: 30049
