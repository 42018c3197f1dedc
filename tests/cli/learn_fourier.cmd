learn tests/cli/data/demos/wipe_right_1.csv tests/cli/data/demos/wipe_right_2.csv -o /tmp/rtlplan_cli_learn/wipe_right --method fourier --harmonics 15 -q
