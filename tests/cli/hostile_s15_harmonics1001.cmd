model eval tests/cli/data/hostile/model_fourier_harmonics1001.json examples/demos/stir_1.csv
