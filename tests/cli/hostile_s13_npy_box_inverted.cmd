learn tests/cli/data/hostile/npy_box_inverted.npy -o /tmp/rtlplan_cli_hostile/m --method fourier
