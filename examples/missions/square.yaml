# A QGroundControl mission flown as its author meant it (docs/missions.md): take-off to 20 m,
# then the four corners of a 100 m square, in the file's order, at the plan's 5 m/s hover
# speed. Nothing else is set: the reference's limits, the end of the flight and its time limit
# come from the mission.
#
#   wayguide run examples/missions/square.yaml -o results/square
name: square
waypoints:
  from_mission: square_100m.plan
guidance:
  laws: [agsmc]
