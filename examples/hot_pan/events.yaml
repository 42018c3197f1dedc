# The paper's Fig. 3 walk-through: hot, then the pan cools, then hot again.
rate: 200
duration: 4
reach_time: {press: 0.5}
events:
  - {t: 0, hot: true}
  - {t: 1.5, hot: false}
  - {t: 3.0, hot: true}
