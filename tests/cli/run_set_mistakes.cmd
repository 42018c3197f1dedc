run examples/whiteboard.yaml --set random.pussh=3 --set scene:observations.stain.latency=100
