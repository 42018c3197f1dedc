model import examples/models/wipe_right.json --demo examples/demos/wipe_right_1.csv -o /tmp/rtlplan_cli_model/x
