time: time_ true
heading_clockwise: true
delimiter: ';'
bracket_prefix_fields: 21474836482
gnore_: true
