rate: 1e12
duration: 6
reach_time: {press: 0.5}
events:
  - {t: 0, hot: true}
  - {t: 2.5, hot: false, cold: true}
