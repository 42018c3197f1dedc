plan examples/whiteboard/whiteboard.yaml --events examples/whiteboard/events.yaml
