run examples/whiteboard.yaml --set start=[0,0,0,-45,0,2,0.8]
