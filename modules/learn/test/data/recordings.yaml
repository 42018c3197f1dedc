# Recordings shaped like a lab's (docs/learning.md §9): the regression suite the learners
# must pass with their default options. Each motion is recorded as the authors' Franka
# demonstrations are (recording: the pace slowing where the path bends, 14× between the
# fastest and the slowest; the recorder repeating a sample where the arm paused; the end
# of a loop missing its start by 0.5–3 cm; one-way strokes of 11–81 cm, the tool turning by
# up to 1.2 rad; 200 samples, or 100 for the cooking strokes), and says what a learned
# model must reach against every demo (check). The shapes are the examples' with other
# sizes and paces, so that the learners are not tuned to one path.
#   rtlplan demos modules/learn/test/data/recordings.yaml all -o DIR -n 2 --format npy
motions:
  # Like the authors' wiping_left: three zig-zag strokes across half a board, back lifted;
  # 1.9 m in 14.7 s, the end about one sample spacing (1 cm) from the start.
  wipe_left:
    duration: 14.7
    strokes: {center: [0.44, -0.28, 0.02], stroke: [0.13, 0, 0], count: 3,
              travel: [0, -0.19, 0], lift: 0.15}
    recording: {speed_ratio: 14, gap: [0.008, 0.012], rest: true}
    check: {rmse: 0.003, period_error: 0.005}
  # Like wiping_right's first demo: the end 0.8 cm from the start, and the arm pausing
  # once (one sample repeated).
  wipe_right:
    duration: 11.6
    strokes: {center: [0.45, 0.26, 0.02], stroke: [0.14, 0, 0], count: 3,
              travel: [0, 0.22, 0], lift: 0.16}
    recording: {speed_ratio: 14, gap: [0.006, 0.01], pauses: 1, rest: true}
    check: {rmse: 0.003, period_error: 0.005}
  # Like wiping_right's second demo: its end 3 cm from its start; four strokes, paused twice.
  wipe_wide:
    duration: 10.8
    strokes: {center: [0.44, 0.25, 0.02], stroke: [0.11, 0, 0], count: 4,
              travel: [0, 0.2, 0], lift: 0.12}
    recording: {speed_ratio: 12, gap: [0.028, 0.032], pauses: 2}
    check: {rmse: 0.003, period_error: 0.005}
  # Like legs: along a leg and round it, back off it, 1.6 m in 7.3 s, the end 0.5 cm from
  # the start.
  legs:
    duration: 7.3
    wrap: {center: [0.4, -0.31, 0.12], travel: [0, 0.31, 0], side: [1, 0, 0],
           radius: 0.1, sweep: 0.55, count: 3, lift: 0.06}
    recording: {speed_ratio: 10, gap: [0.004, 0.006], pauses: 1, rest: true}
    check: {rmse: 0.003, period_error: 0.005}
  # Like hands: 2.2 m round a thin limb in 13.4 s, the end 3 cm from the start.
  hands:
    duration: 13.4
    wrap: {center: [0.41, 0.38, 0.38], travel: [0.2, 0, 0], side: [0, 1, 0],
           radius: 0.09, sweep: 1.2, count: 4, lift: 0.08}
    recording: {speed_ratio: 14, gap: [0.029, 0.033], extent: [0.3, 1.3]}
    # 3.5 mm: where a 3 cm gap lies along the path (the recording stopped short of the start
    # or ran past it), a motion of period T is 3 cm from the recording's last sample at T,
    # which alone costs 3 cm / √200 = 2.1 mm of RMSE; away from the seam it is within 1 mm.
    check: {rmse: 0.0035, period_error: 0.005}
  # Like back: one way across a curved patch, two strokes while travelling 42 cm, 5.4 s.
  back:
    duration: 5.4
    strokes: {center: [0.42, 0.46, 0.3], stroke: [0, 0.075, 0], count: 6,
              travel: [0.21, 0, 0], curvature: [0, -1.5]}
    recording: {speed_ratio: 8, extent: [0, 0.5], pauses: 1}
    check: {rmse: 0.002}
  # The cooking strokes: full pose, 100 samples, one way.
  # Scooping: 11 cm across the pot, dipping 6 cm, the spoon turning 1.2 rad.
  scoop:
    duration: 3.5
    strokes: {center: [0.56, -0.05, 0.14], stroke: [0, 0, -0.06], count: 1,
              travel: [0.055, 0, 0]}
    turn: {amplitude: [0, 0.6, 0], phase: [0, -1.5708, 0]}
    recording: {speed_ratio: 6, extent: [0, 0.5], samples: 100}
    check: {rmse: 0.002, orientation_rmse: 0.02}
  # Stirring along the pan: three small circles' worth of strokes over 16 cm, the spoon
  # tilting back and forth.
  stir:
    duration: 4.5
    strokes: {center: [0.4, -0.28, 0.08], stroke: [0.04, 0, 0], count: 3,
              travel: [0, 0.08, 0]}
    turn: {amplitude: [0.3, 0.25, 0], phase: [0, 1.5708, 0], count: 3}
    recording: {speed_ratio: 8, extent: [0, 0.5], samples: 100, pauses: 1}
    check: {rmse: 0.002, orientation_rmse: 0.02}
  # Dropping: 30 cm over a lift of 5 cm, tipping the spoon 1.1 rad.
  drop:
    duration: 3.0
    strokes: {center: [0.45, -0.1, 0.2], stroke: [0, 0, 0.05], count: 1,
              travel: [0, 0.15, 0]}
    turn: {amplitude: [0.55, 0, 0], phase: [-1.5708, 0, 0]}
    recording: {speed_ratio: 5, extent: [0, 0.5], samples: 100}
    check: {rmse: 0.002, orientation_rmse: 0.02}
  # Transit: 81 cm from the pot to the plate over an arc 8 cm high, the spoon held level.
  transit:
    duration: 4.0
    strokes: {center: [0.45, 0.0, 0.3], stroke: [0, 0, 0.08], count: 1,
              travel: [0, 0.405, 0]}
    turn: {amplitude: [0.1, 0, 0.15], phase: [0, 0, 0.5]}
    recording: {speed_ratio: 4, extent: [0, 0.5], samples: 100, pauses: 1}
    check: {rmse: 0.002, orientation_rmse: 0.02}
  # Transit and drop: 50 cm across, tipping 1.2 rad on the way.
  transit_drop:
    duration: 4.5
    strokes: {center: [0.5, 0.05, 0.25], stroke: [0, 0, 0.06], count: 1,
              travel: [0.08, 0.23, 0]}
    turn: {amplitude: [0.6, 0.1, 0], phase: [-1.5708, 0, 0]}
    recording: {speed_ratio: 6, extent: [0, 0.5], samples: 100}
    check: {rmse: 0.002, orientation_rmse: 0.02}
