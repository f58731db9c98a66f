name: random_30004
description: seeded random scenario, 3 obstacles
start:
- 0.68
- 5.46
- 0.5
goal:
- 2.58
- -2.54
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
  - -1.07
  - 4.15
  - 0.53
  size:
  - 1.06
  - 1.06
  - 1.06
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.9
  - -0.44
  - 0.49
  size:
  - 0.98
  - 0.98
  - 0.98
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.14
  - 3.52
  - 0.355
  size:
  - 0.71
  - 0.71
  - 0.71
seed: 30004
