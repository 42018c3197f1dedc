rate: 200
duration: 1e9
reach_time: {press: 0.5}
events:
  - {t: 0, hot: true}
  - {t: 2.5, hot: false, cold: true}
