runn examples/whiteboard.yaml
