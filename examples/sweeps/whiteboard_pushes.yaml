# How often does the whiteboard task miss a deadline, or fail any other verdict, when it
# is pushed at random with forces up to 30 N and its camera sees stains late?
#   rtlplan sweep examples/sweeps/whiteboard_pushes.yaml --out pushes.sqlite
#   rtlplan sweep report pushes.sqlite --plots pushes-plots
#   rtlplan falsify examples/sweeps/whiteboard_pushes.yaml --out pushes.sqlite --worst worst.yaml
# The keys of 'set', 'axes' and 'parameters' are those of `rtlplan run --set`
# (docs/sweeps.md §2): the scenario's own, or the scene's or the spec's after scene:/spec:.
name: whiteboard under pushes and camera latency
scenarios: [../whiteboard.yaml]
seeds: {from: 1, count: 5}
set:
  random.push: 3            # three random pushes per run, besides the scripted one
  random.stain: 2           # and two random stains
axes:
  scene:random.push.force: [[5, 15], [15, 30]]          # N, horizontal
  scene:observations.stain.latency: [0.0, 0.3]           # s, the camera's delay
falsify:
  verdict: STL deadlines
  parameters:
    scene:observations.stain.latency: [0.0, 0.6]         # s
    events.3.push.1: [-60, -10]                          # N: the scripted push, sideways
  budget: 24
  method: de
