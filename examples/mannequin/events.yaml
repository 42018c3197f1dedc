# Fig. 5: legs, then hands, the person gestures at the back, the towel dries (dip it),
# the person squeezes it at the bowl, wiping continues.
rate: 200
duration: 14
reach_time: {dp: 1.5, bp: 1.0}
events:
  - {t: 0, wet: true, leg: true}
  - {t: 2, leg: false}
  - {t: 4, back: true}
  - {t: 6, back: false}
  - {t: 7, wet: false}
  - {t: 8.5, wet: true, human: true}
  - {t: 10, human: false}
