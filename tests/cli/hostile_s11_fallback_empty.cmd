check tests/cli/data/hostile/spec_fallback_empty.yaml
