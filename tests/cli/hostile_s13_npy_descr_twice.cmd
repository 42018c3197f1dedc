learn tests/cli/data/hostile/npy_dup_descr.npy -o /tmp/rtlplan_cli_hostile/m --method fourier
