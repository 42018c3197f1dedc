scene: fuzz seed
workspace: {min: [0.15, -0.7, -0.8], max: [0.8, 0.7, 0.8]}
bodies:
  board:
    box: {center: [0.45, 0.0, 0.015], half: [0.2, 0.5, 0.005]}
    contact: true
    wipeable: {cell: 0.005, pad_radius: 0.03, remove_below: 0.05, latency: 0.3}
    obstacle: {margin: -0.01}
  bowl:
    cylinder: {center: [0.66, -0.08, 0.03], axis: [0, 0, 1], radius: 0.06, half_length: 0.03}
    obstacle: {margin: 0.02}
holdables:
  eraser: {size: [0.03, 0.015, 0.01], held: true, drop_force: 25, lands_on: board, picked_by: eraser}
timers:
  towel: {duration: 30, running: true, started_by: bowl}
flags:
  back: false
choices:
  side: {options: [left, right], initial: left}
people:
  person:
    present: true
    served_by: bowl
    bodies:
      hand: {capsule: {center: [0.65, 0.25, 0.22], axis: [1, 1, -0.5], radius: 0.04, half_length: 0.07}, obstacle: {margin: 0.1}}
targets:
  stain: {stain: board}
  eraser: {holdable: eraser}
  bowl: [0.66, -0.08, 0.25]
  hand: {person: person, body: hand, offset: [0, 0, 0.05]}
observations:
  eraser: {holding: eraser}
  left: {choice: side, is: left}
  stain: {dirty: board}
  wet: {timer: towel}
  back: {flag: back}
  human: {present: person}
  at_stain: {near: stain, within: 0.05}
random:
  stain: {on: board, radius: [0.02, 0.03], inset: 0.02}
  push: {force: [5, 20], up: [0, 5], duration: [0.2, 0.5]}
  choose: side
  drop: eraser
  set: {flag: back, hold: [5, 15]}
  enter: person
  dry: towel
