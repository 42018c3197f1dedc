model eval examples/models/wipe_left.json examples/demos/wipe_right_1.csv --strict
