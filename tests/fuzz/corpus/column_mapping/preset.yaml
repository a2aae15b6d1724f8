preset: nanobench
length_scale: 0.001
