#include "rtlplan/ds/mlp.h"

#include <cmath>

#include "rtlplan/core/error.h"

namespace rtlplan::ds {

// The two shapes of the authors' networks, 3-64-64-64-3 (position) and 7-64-64-64-6
// (full pose), in fixed-size matrices: the position net uses the first 3 columns of w0
// and the first 3 rows of w3.
struct Mlp::Fixed {
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  bool pose = false;
  Eigen::Matrix<float, 64, 7> w0 = Eigen::Matrix<float, 64, 7>::Zero();
  Eigen::Matrix<float, 64, 1> b0;
  Eigen::Matrix<float, 64, 64> w1, w2;
  Eigen::Matrix<float, 64, 1> b1, b2;
  Eigen::Matrix<float, 6, 64> w3 = Eigen::Matrix<float, 6, 64>::Zero();
  Eigen::Matrix<float, 6, 1> b3 = Eigen::Matrix<float, 6, 1>::Zero();

  template <int In, int Out>
  void Run(const float* x, float* y) const noexcept {
    const Eigen::Map<const Eigen::Matrix<float, In, 1>> in(x);
    Eigen::Matrix<float, 64, 1> h = (w0.leftCols<In>() * in + b0).array().tanh();
    Eigen::Matrix<float, 64, 1> g = (w1 * h + b1).array().tanh();
    h = (w2 * g + b2).array().tanh();
    Eigen::Map<Eigen::Matrix<float, Out, 1>> out(y);
    out = w3.topRows<Out>() * h + b3.head<Out>();
  }
};

Mlp::Mlp(std::vector<Layer> layers) : layers_(std::move(layers)) {
  RTLPLAN_THROW_UNLESS(!layers_.empty(), layers_.size());
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const Layer& l = layers_[i];
    RTLPLAN_THROW_UNLESS(l.weight.rows() >= 1 && l.weight.cols() >= 1, l.weight.rows(),
                         l.weight.cols());
    RTLPLAN_THROW_UNLESS(l.weight.rows() <= kMaxWidth && l.weight.cols() <= kMaxWidth,
                         l.weight.rows(), l.weight.cols(), kMaxWidth);
    RTLPLAN_THROW_UNLESS(l.bias.size() == l.weight.rows(), i, l.bias.size(), l.weight.rows());
    if (i > 0)
      RTLPLAN_THROW_UNLESS(l.weight.cols() == layers_[i - 1].weight.rows(), i, l.weight.cols(),
                           layers_[i - 1].weight.rows());
    RTLPLAN_THROW_UNLESS(l.weight.allFinite() && l.bias.allFinite(), i);
  }
  const std::vector<int> shape = sizes();
  const bool position = shape == std::vector<int>{3, 64, 64, 64, 3};
  if (position || shape == std::vector<int>{7, 64, 64, 64, 6}) {
    fixed_ = std::make_unique<Fixed>();
    fixed_->pose = !position;
    fixed_->w0.leftCols(shape[0]) = layers_[0].weight;
    fixed_->b0 = layers_[0].bias;
    fixed_->w1 = layers_[1].weight;
    fixed_->b1 = layers_[1].bias;
    fixed_->w2 = layers_[2].weight;
    fixed_->b2 = layers_[2].bias;
    fixed_->w3.topRows(shape[4]) = layers_[3].weight;
    fixed_->b3.head(shape[4]) = layers_[3].bias;
  }
}

Mlp::Mlp(const Mlp& other) : Mlp(other.layers_) {}
Mlp& Mlp::operator=(const Mlp& other) {
  if (this != &other) *this = Mlp(other.layers_);
  return *this;
}
Mlp::Mlp(Mlp&&) noexcept = default;
Mlp& Mlp::operator=(Mlp&&) noexcept = default;
Mlp::~Mlp() = default;

std::vector<int> Mlp::sizes() const {
  std::vector<int> s{static_cast<int>(layers_.front().weight.cols())};
  for (const Layer& l : layers_) s.push_back(static_cast<int>(l.weight.rows()));
  return s;
}

Result<Mlp> Mlp::FromArrays(const std::vector<NpyArray>& arrays, std::string_view source) {
  auto fail = [&](std::size_t record, const std::string& what) {
    Diagnostic d;
    d.source = std::string(source);
    d.message =
        "record " + std::to_string(record) +
        (record < arrays.size() ? " at byte " + std::to_string(arrays[record].offset) : "") + ": " +
        what;
    return Result<Mlp>::Failure({d});
  };
  if (arrays.size() < 2 || arrays.size() % 2 != 0)
    return fail(arrays.size(), "expected weight/bias pairs W0, b0, …, Wk, bk; found " +
                                   std::to_string(arrays.size()) + " arrays");
  std::vector<Layer> layers;
  for (std::size_t k = 0; k < arrays.size(); k += 2) {
    const NpyArray& w = arrays[k];
    const NpyArray& b = arrays[k + 1];
    if (w.shape.size() != 2 || w.shape[0] < 1 || w.shape[1] < 1)
      return fail(k, "expected a weight matrix (out, in), got shape " + w.ShapeString());
    if (w.shape[0] > kMaxWidth || w.shape[1] > kMaxWidth)
      return fail(k, "layer wider than " + std::to_string(kMaxWidth) + ": " + w.ShapeString());
    if (b.shape.size() != 1 || b.shape[0] != w.shape[0])
      return fail(k + 1, "expected a bias of shape (" + std::to_string(w.shape[0]) + ",), got " +
                             b.ShapeString());
    if (!layers.empty() && w.shape[1] != layers.back().weight.rows())
      return fail(k, "input size " + std::to_string(w.shape[1]) +
                         " does not match the previous layer's output " +
                         std::to_string(layers.back().weight.rows()));
    Layer l;
    l.weight.resize(w.shape[0], w.shape[1]);
    l.bias.resize(b.shape[0]);
    for (std::int64_t r = 0; r < w.shape[0]; ++r) {
      for (std::int64_t c = 0; c < w.shape[1]; ++c) {
        const double v = w.data[static_cast<std::size_t>(r * w.shape[1] + c)];
        if (!std::isfinite(v) || std::abs(v) > kMaxWeight)
          return fail(k, "weight (" + std::to_string(r) + ", " + std::to_string(c) +
                             ") is not a finite number of magnitude at most 1e4");
        l.weight(r, c) = static_cast<float>(v);
      }
    }
    for (std::int64_t r = 0; r < b.shape[0]; ++r) {
      const double v = b.data[static_cast<std::size_t>(r)];
      if (!std::isfinite(v) || std::abs(v) > kMaxWeight)
        return fail(k + 1, "bias " + std::to_string(r) +
                               " is not a finite number of magnitude at most 1e4");
      l.bias[r] = static_cast<float>(v);
    }
    layers.push_back(std::move(l));
  }
  return Mlp(std::move(layers));
}

std::vector<NpyArray> Mlp::ToArrays() const {
  std::vector<NpyArray> out;
  for (const Layer& l : layers_) {
    NpyArray w;
    w.shape = {l.weight.rows(), l.weight.cols()};
    for (Eigen::Index r = 0; r < l.weight.rows(); ++r)
      for (Eigen::Index c = 0; c < l.weight.cols(); ++c) w.data.push_back(l.weight(r, c));
    NpyArray b;
    b.shape = {l.bias.size()};
    for (Eigen::Index r = 0; r < l.bias.size(); ++r) b.data.push_back(l.bias[r]);
    out.push_back(std::move(w));
    out.push_back(std::move(b));
  }
  return out;
}

void Mlp::Evaluate(const float* x, float* y) const noexcept {
  if (fixed_) {
    if (fixed_->pose) {
      fixed_->Run<7, 6>(x, y);
    } else {
      fixed_->Run<3, 3>(x, y);
    }
    return;
  }
  // General shapes: ping-pong between two stack buffers.
  alignas(32) float buffer[2][kMaxWidth];
  const float* in = x;
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    const Layer& l = layers_[k];
    const Eigen::Index out_n = l.weight.rows(), in_n = l.weight.cols();
    const bool last = k + 1 == layers_.size();
    float* out = last ? y : buffer[k % 2];
    Eigen::Map<Eigen::VectorXf> o(out, out_n);
    o.noalias() = l.weight * Eigen::Map<const Eigen::VectorXf>(in, in_n);
    o += l.bias;
    if (!last) o = o.array().tanh();
    in = out;
  }
}

Eigen::Vector3d Mlp::Evaluate3(const Eigen::Vector3d& x) const noexcept {
  const float in[3] = {static_cast<float>(x[0]), static_cast<float>(x[1]),
                       static_cast<float>(x[2])};
  float out[kMaxWidth];
  Evaluate(in, out);
  return {out[0], out[1], out[2]};
}

}  // namespace rtlplan::ds
