max_step_fraction: 0.9
step_length: 60
