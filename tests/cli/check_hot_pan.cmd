check examples/hot_pan/hot_pan.yaml
