check examples/deadlock/deadlock.yaml
