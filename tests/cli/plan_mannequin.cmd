plan examples/mannequin/mannequin.yaml --events examples/mannequin/events.yaml
