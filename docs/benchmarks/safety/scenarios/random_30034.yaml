name: random_30034
description: seeded random scenario, 3 obstacles
start:
- 0.95
- 5.48
- 0.5
goal:
- 2.62
- -4.23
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
  - -1.89
  - 3.0
  - 0.47
  size:
  - 0.94
  - 0.94
  - 0.94
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.84
  - 3.98
  - 0.26
  size:
  - 0.52
  - 0.52
  - 0.52
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.82
  - 4.68
  - 0.52
  size:
  - 1.04
  - 1.04
  - 1.04
seed: 30034
