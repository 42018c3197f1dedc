// The checkpoint metric, shared by the libtorch trainer and builds without it.
#include <cmath>

#include "cycle_period.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/learn/node_trainer.h"

namespace rtlplan::learn {

double RolloutRmse(const ds::Mlp& mlp, const ds::Demonstration& demo, int steps_per_sample) {
  const int n = static_cast<int>(demo.position.size());
  if (n < 2 || steps_per_sample < 1) return 0.0;
  const double h = 1.0 / ((n - 1) * steps_per_sample);
  const std::vector<Vec3> path = ds::Rollout([&](const Vec3& x) { return mlp.Evaluate3(x); },
                                             demo.position[0], h, (n - 1) * steps_per_sample);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3& p = path[static_cast<std::size_t>(i * steps_per_sample)];
    if (!p.allFinite()) return 1e300;
    sum += (p - demo.position[static_cast<std::size_t>(i)]).squaredNorm();
  }
  return std::sqrt(sum / n);
}

double RolloutPeriod(const ds::Mlp& mlp, const ds::Demonstration& demo, int steps_per_sample) {
  const int n = static_cast<int>(demo.position.size());
  if (n < 2 || steps_per_sample < 1) return 0.0;
  const int per_period = (n - 1) * steps_per_sample;
  return CyclePeriod([&](const Vec3& x) { return mlp.Evaluate3(x); }, demo.position[0],
                     1.0 / per_period, per_period);
}

}  // namespace rtlplan::learn
