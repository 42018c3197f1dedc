learn tests/cli/data/demos/wipe_right_1.csv tests/cli/data/demos/wipe_right_1.csv -o /tmp/rtlplan_cli_learn/twice --method fourier --harmonics 15 --no-plot -q
