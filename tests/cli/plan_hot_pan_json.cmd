plan examples/hot_pan/hot_pan.yaml --events examples/hot_pan/events.yaml --json
