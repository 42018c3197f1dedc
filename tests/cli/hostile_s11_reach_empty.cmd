check tests/cli/data/hostile/spec_reach_empty.yaml
