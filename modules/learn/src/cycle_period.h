#pragma once
// The period of a rolled-out cycle, shared by the report (evaluate.cc) and the Neural-ODE
// trainer's time scale (rollout_rmse.cc).
#include <cstddef>
#include <vector>

#include "rtlplan/ds/motion_model.h"

namespace rtlplan::learn {

// From x0, three guessed periods of `per_period` RK4 steps of size h: the time of the
// closest return, after the first half period, to where the rollout is after one period
// (on the cycle by then); 0 when it comes no closer than 2 cm.
template <class Field>
double CyclePeriod(const Field& field, const Vec3& x0, double h, int per_period) {
  const std::vector<Vec3> path = ds::Rollout(field, x0, h, 3 * per_period);
  const Vec3 anchor = path[static_cast<std::size_t>(per_period)];
  double best = 1e300;
  int at = -1;
  for (int i = per_period + per_period / 2; i <= 3 * per_period - per_period / 4; ++i) {
    const double dist = (path[static_cast<std::size_t>(i)] - anchor).norm();
    if (dist < best) {
      best = dist;
      at = i;
    }
  }
  return at > 0 && best < 0.02 ? (at - per_period) * h : 0.0;
}

}  // namespace rtlplan::learn
