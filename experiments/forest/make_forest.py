#!/usr/bin/python3
"""Draws the forest of scenario.yaml: 22 trees (vertical cylinders), 8 boxes and 8 places in a
14 m x 14 m x 4 m workspace, from a fixed seed. Run once; the YAML it prints is what ships (the
shipped file was then commented by hand)."""
import math
import random

rng = random.Random(7)
LO, HI = -1.0, 13.0
obstacles = []


def gap_to_obstacles(x, y, z=None):
    best = 1e9
    for o in obstacles:
        if o[0] == "cyl":
            _, cx, cy, r, _, _ = o
            d = math.hypot(x - cx, y - cy) - r
        else:
            _, x0, y0, x1, y1, h = o
            dx = max(x0 - x, 0, x - x1)
            dy = max(y0 - y, 0, y - y1)
            d = math.hypot(dx, dy) if (dx > 0 or dy > 0) else -min(x - x0, x1 - x, y - y0, y1 - y)
            if z is not None and z > h:
                d = max(d, z - h) if d < 0 else math.hypot(d, z - h)
        best = min(best, d)
    return best


while sum(o[0] == "box" for o in obstacles) < 8:
    w, d = rng.uniform(0.8, 2.0), rng.uniform(0.8, 2.0)
    x0, y0 = rng.uniform(0.5, 11.5 - w), rng.uniform(0.5, 11.5 - d)
    h = rng.choice([1.2, 2.0, 3.0, 4.0])
    cx, cy = x0 + w / 2, y0 + d / 2
    if math.hypot(cx, cy) < 2.5 or gap_to_obstacles(cx, cy) < max(w, d) / 2 + 1.3:
        continue
    obstacles.append(("box", x0, y0, x0 + w, y0 + d, h))
while sum(o[0] == "cyl" for o in obstacles) < 22:
    x, y, r = rng.uniform(0, 12), rng.uniform(0, 12), rng.uniform(0.15, 0.35)
    if math.hypot(x, y) < 2.0 or gap_to_obstacles(x, y) < r + 1.2:
        continue
    obstacles.append(("cyl", x, y, r, 0.0, 4.0))

places = []
while len(places) < 8:
    x, y, z = rng.uniform(0, 12), rng.uniform(0, 12), rng.choice([1.0, 1.5, 2.0, 2.5])
    if gap_to_obstacles(x, y, z) < 0.9 or any(math.hypot(x - p[0], y - p[1]) < 2.5 for p in places):
        continue
    if math.hypot(x, y) < 2.0:
        continue
    places.append((x, y, z, rng.choice([0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, -0.5, -1.0, -1.5, -2.0])))

print("    obstacles:")
for o in obstacles:
    if o[0] == "box":
        _, x0, y0, x1, y1, h = o
        print(f"      - {{type: box, min: [{x0:.2f}, {y0:.2f}, 0], max: [{x1:.2f}, {y1:.2f}, {h:.1f}]}}")
    else:
        _, x, y, r, z0, z1 = o
        print(f"      - {{type: cylinder, center: [{x:.2f}, {y:.2f}], radius: {r:.2f}, z_min: {z0:.0f}, z_max: {z1:.0f}}}")
print("places:\n  list:")
for i, p in enumerate(places):
    print(f"    - {{name: {chr(65 + i)}, position: [{p[0]:.2f}, {p[1]:.2f}, {p[2]:.1f}], heading: {p[3]}}}")
