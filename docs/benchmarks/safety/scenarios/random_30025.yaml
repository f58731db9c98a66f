name: random_30025
description: seeded random scenario, 8 obstacles
start:
- 0.09
- 6.63
- 0.5
goal:
- -0.19
- -2.55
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
  - 2.43
  - 3.35
  - 0.565
  size:
  - 1.13
  - 1.13
  - 1.13
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.04
  - 4.15
  - 0.33
  size:
  - 0.66
  - 0.66
  - 0.66
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.75
  - -4.46
  - 0.44
  size:
  - 0.88
  - 0.88
  - 0.88
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.11
  - 5.24
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o5
  label: box
  confidence: 1.0
  center:
  - 2.55
  - 0.48
  - 0.26
  size:
  - 0.52
  - 0.52
  - 0.52
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.72
  - 0.06
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o7
  label: box
  confidence: 1.0
  center:
  - 1.77
  - -2.29
  - 0.53
  size:
  - 1.06
  - 1.06
  - 1.06
- id: o8
  label: box
  confidence: 1.0
  center:
  - -2.39
  - 1.18
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
seed: 30025
