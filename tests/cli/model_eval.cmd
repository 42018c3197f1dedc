model eval examples/models/wipe_right.json examples/demos/wipe_right_1.csv examples/demos/wipe_right_2.csv examples/demos/wipe_right_3.csv
