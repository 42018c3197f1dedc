check tests/cli/data/hostile/spec_response8.yaml
