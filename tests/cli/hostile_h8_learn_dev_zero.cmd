learn /dev/zero -o /tmp/rtlplan_cli_hostile/m --method fourier
