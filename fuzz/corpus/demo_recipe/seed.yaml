motions:
  stir:
    duration: 4
    strokes: {center: [0.5, 0.1, 0.05], stroke: [0.04, 0, 0], count: 1, travel: [0, 0.04, 0]}
  bumps:
    duration: 600
    strokes: {center: [-10, 10, 0], stroke: [0, 0, 2], count: 20, travel: [2, 0, 0], lift: 2,
              curvature: [-100, 100]}
  arm-2:
    duration: 0.001
    wrap: {center: [0.4, 0.2, 0.3], travel: [0, 0, 0.1], side: [1, 1, 0], up: [-1, 1, 0],
           radius: 0.04, sweep: 3.141592653589793, count: 5, lift: 0.05}
  spin:
    duration: 3
    wrap: {center: [0, 0, 0], travel: [0, 0, 0], side: [0, 1, 0], radius: 2, sweep: 1, count: 1}
