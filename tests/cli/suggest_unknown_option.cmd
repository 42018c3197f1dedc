run examples/whiteboard.yaml --durration 10
