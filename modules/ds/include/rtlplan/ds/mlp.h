#pragma once
/// @file
/// The learned vector field of a nominal motion: a tanh MLP, evaluated in float in
/// the 1 kHz loop (docs/learning.md §6: float, because Eigen vectorises tanh for
/// float only; outputs differ from double by ~1e-6 m per normalised time).
///
///     h_1 = tanh(W_0 x + b_0), …, h_k = tanh(W_{k-1} h_{k-1} + b_{k-1}),  y = W_k h_k + b_k
///
/// Weights are (out, in), applied as W·x + b, no activation on the output layer: the
/// layout of the authors' `.eqx` files (an `equinox.nn.MLP`, docs/formats.md §4),
/// read from an `.npy` stream W0, b0, …, Wk, bk. Input: position in m (base frame);
/// output: dx/ds in m per unit of normalised time s = t/T. A full-pose network takes
/// [p (3), q (4, w first)] and gives [v (3), ω (3)] per unit of normalised time.
///
/// The common 3 → 64 → 64 → 64 → 3 network and the full-pose 7 → 64 → 64 → 64 → 6 run
/// through fixed-size code; any other
/// shape (width ≤ 256) through a general path with stack buffers.
/// Allocates: at construction only.  Throws: at construction only.  `Evaluate` is
/// real-time safe and thread-safe.
#include <Eigen/Core>
#include <memory>
#include <string_view>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/ds/npy.h"

namespace rtlplan::ds {

class Mlp {
 public:
  static constexpr int kMaxWidth = 256;
  /// Weights and biases read from files lie within ±kMaxWeight (trained networks hold
  /// values of order 1–100; larger ones overflow float to infinity).
  static constexpr double kMaxWeight = 1e4;

  struct Layer {
    Eigen::MatrixXf weight;  ///< (out, in)
    Eigen::VectorXf bias;    ///< (out)
  };

  /// @throws std::invalid_argument on inconsistent shapes, widths beyond kMaxWidth,
  /// fewer than one layer, or non-finite values.
  explicit Mlp(std::vector<Layer> layers);
  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);
  Mlp(Mlp&&) noexcept;
  Mlp& operator=(Mlp&&) noexcept;
  ~Mlp();

  /// From the arrays of an `.npy` stream (W0, b0, …): shapes checked, NaNs and values
  /// beyond ±kMaxWeight refused.
  static Result<Mlp> FromArrays(const std::vector<NpyArray>& arrays, std::string_view source);
  /// The arrays to write (float32), in the same order.
  std::vector<NpyArray> ToArrays() const;

  int input_size() const noexcept { return static_cast<int>(layers_.front().weight.cols()); }
  int output_size() const noexcept { return static_cast<int>(layers_.back().weight.rows()); }
  const std::vector<Layer>& layers() const noexcept { return layers_; }
  /// Layer sizes, input first: {3, 64, 64, 64, 3}.
  std::vector<int> sizes() const;
  /// True when a fixed-size code path is used (3-64-64-64-3 or 7-64-64-64-6).
  bool specialised() const noexcept { return fixed_ != nullptr; }

  /// y = mlp(x); x has input_size() values, y output_size(). Real-time safe.
  void Evaluate(const float* x, float* y) const noexcept;
  /// The same for a 3-D position, in double at the interface (input_size() must be 3).
  Eigen::Vector3d Evaluate3(const Eigen::Vector3d& x) const noexcept;

 private:
  struct Fixed;  // the 3-64-64-64-3 or 7-64-64-64-6 weights in fixed-size matrices
  std::vector<Layer> layers_;
  std::unique_ptr<Fixed> fixed_;
};

}  // namespace rtlplan::ds
