run examples/whiteboard.yaml --duration 1 --report /dev/null
