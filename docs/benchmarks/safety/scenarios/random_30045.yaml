name: random_30045
description: seeded random scenario, 8 obstacles
start:
- 0.06
- 5.04
- 0.5
goal:
- 0.32
- -6.81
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
  - 1.72
  - -0.18
  - 0.3
  size:
  - 0.6
  - 0.6
  - 0.6
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.2
  - -4.34
  - 0.595
  size:
  - 1.19
  - 1.19
  - 1.19
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.93
  - 0.14
  - 0.35
  size:
  - 0.7
  - 0.7
  - 0.7
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.68
  - 3.69
  - 0.455
  size:
  - 0.91
  - 0.91
  - 0.91
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.55
  - -5.54
  - 0.4
  size:
  - 0.8
  - 0.8
  - 0.8
- id: o6
  label: box
  confidence: 1.0
  center:
  - -0.72
  - -0.38
  - 0.275
  size:
  - 0.55
  - 0.55
  - 0.55
- id: o7
  label: box
  confidence: 1.0
  center:
  - 1.42
  - 1.95
  - 0.55
  size:
  - 1.1
  - 1.1
  - 1.1
- id: o8
  label: box
  confidence: 1.0
  center:
  - -1.78
  - 4.28
  - 0.31
  size:
  - 0.62
  - 0.62
  - 0.62
seed: 30045
