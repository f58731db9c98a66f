name: random_10002
description: seeded random scenario, 8 obstacles
start:
- 1.72
- 6.82
- 0.5
goal:
- -1.08
- -6.83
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
  - -1.25
  - 0.54
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.46
  - 1.61
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.94
  - -1.79
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.62
  - 3.14
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.95
  - 4.53
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.87
  - 0.21
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - -1.16
  - -2.37
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o8
  label: box
  confidence: 1.0
  center:
  - 0.01
  - -0.15
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10002
