run tests/cli/data/hostile/scenario_9_obstacles.yaml --duration 1
