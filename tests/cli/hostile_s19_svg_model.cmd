run tests/cli/data/hostile/scenario_svg_model.yaml --duration 1
