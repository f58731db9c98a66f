name: random_10009
description: seeded random scenario, 7 obstacles
start:
- -1.02
- 5.44
- 0.5
goal:
- 1.19
- -5.95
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
  - 0.31
  - 1.14
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.31
  - 2.87
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -2.41
  - -3.1
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.46
  - -2.83
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.47
  - -4.6
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.79
  - 4.56
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - 1.07
  - -0.87
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10009
