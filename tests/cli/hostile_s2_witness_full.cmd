check examples/deadlock/deadlock.yaml --witness /dev/full
