time: time_us
time_scale: 1e-6
position: [x, y, z]
velocity: [vx, vy, vz]
heading: yaw
setpoint: [sx, sy, sz]
setpoint_heading: syaw
angles_in_degrees: true
z_down: true
heading_clockwise: true
delimiter: ';'
bracket_prefix_fields: 2
ignore_units_in_names: true
