learn tests/cli/data/demos/back_stroke.csv -o /tmp/rtlplan_cli_learn/back --no-plot -q
