learn tests/cli/data/demos/wipe_right_1.csv -o /tmp --method fourier -q
