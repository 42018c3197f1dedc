learn tests/cli/data/hostile/npy_six_columns.npy -o /tmp/rtlplan_cli_hostile/m --method fourier
