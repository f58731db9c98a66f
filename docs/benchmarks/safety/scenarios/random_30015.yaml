name: random_30015
description: seeded random scenario, 5 obstacles
start:
- 0.13
- 6.34
- 0.5
goal:
- -2.57
- -4.66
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
  - 1.53
  - 0.77
  - 0.45
  size:
  - 0.9
  - 0.9
  - 0.9
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.32
  - -2.22
  - 0.54
  size:
  - 1.08
  - 1.08
  - 1.08
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.08
  - -5.73
  - 0.27
  size:
  - 0.54
  - 0.54
  - 0.54
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.01
  - -5.03
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.36
  - 1.34
  - 0.435
  size:
  - 0.87
  - 0.87
  - 0.87
seed: 30015
