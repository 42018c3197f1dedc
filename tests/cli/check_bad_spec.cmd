check tests/cli/data/bad_spec.yaml
