// Builds without libtorch: the trainer says so, and everything else still works
// (the Fourier method, loading and running models trained elsewhere).
#include "rtlplan/learn/node_trainer.h"

namespace rtlplan::learn {

bool NodeTrainerAvailable() noexcept { return false; }

Result<NodeTrainResult> TrainNode(const std::vector<ds::Demonstration>&, const NodeTrainOptions&,
                                  const std::function<void(const NodeProgress&)>&) {
  Diagnostic d;
  d.source = "rtlplan learn";
  d.message =
      "this build has no libtorch, so Neural-ODE training is unavailable; install libtorch-dev "
      "(scripts/install-deps does) and reconfigure, or use --method fourier";
  return Result<NodeTrainResult>::Failure({d});
}

}  // namespace rtlplan::learn
