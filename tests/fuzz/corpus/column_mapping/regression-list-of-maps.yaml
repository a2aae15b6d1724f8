time: time_us
time_scale: 2e-6
position: [x, y, :]
velocity: [vx, vy@, vz]
heading: yw
setpoint: [sx, sy, sz]
setpoint_heading: syaw
angles_in_degrees: true
z_down: true
heading_clockwise: true
delnits_in_names: true
