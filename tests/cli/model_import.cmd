model import examples/models/wipe_right.npy --demo examples/demos/wipe_right_1.csv -o /tmp/rtlplan_cli_model/wipe_right --no-plot
