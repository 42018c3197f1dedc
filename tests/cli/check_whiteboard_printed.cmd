check examples/whiteboard/printed.yaml
