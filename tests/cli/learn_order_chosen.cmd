learn tests/cli/data/demos/wipe_right_1.csv -o /tmp/rtlplan_cli_learn/chosen --no-plot -q
