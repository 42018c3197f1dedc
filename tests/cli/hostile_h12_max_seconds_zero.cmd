learn examples/demos/wipe_left_1.csv -o /tmp/rtlplan_cli_hostile/m --method node --max-seconds 0
