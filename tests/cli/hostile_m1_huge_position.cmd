learn tests/cli/data/hostile/demo_1e308.csv -o /tmp/rtlplan_cli_hostile/m --method fourier
