# Fig. 4: wipe left, the user switches to right, a stain appears (reach it, wipe it,
# resume), a person knocks the eraser out of the gripper (reach it, pick it up, resume).
rate: 200
duration: 12
reach_time: {sp: 1.0, ep: 1.5}
events:
  - {t: 0, eraser: true, left: true}
  - {t: 2, left: false}
  - {t: 4, stain: true}
  - {t: 5, at_stain: true}
  - {t: 6.5, stain: false, at_stain: false}
  - {t: 8, eraser: false}
  - {t: 9.5, eraser: true}
  - {t: 11, left: true}
