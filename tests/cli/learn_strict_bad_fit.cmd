learn tests/cli/data/demos/wipe_right_1.csv -o /tmp/rtlplan_cli_learn/bad --method fourier --harmonics 1 --strict --no-plot -q
