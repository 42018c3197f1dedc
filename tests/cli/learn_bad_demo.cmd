learn tests/cli/data/demos/bad.csv -o /tmp/rtlplan_cli_learn/bad --method fourier -q
