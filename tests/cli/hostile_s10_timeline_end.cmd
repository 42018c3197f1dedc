plan examples/hot_pan/hot_pan.yaml --events tests/cli/data/hostile/timeline_after_end.yaml
