name: minimal
waypoints:
  - [1, 0, 1, 0]
