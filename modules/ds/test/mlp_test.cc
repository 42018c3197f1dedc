// The float MLP against a plain double evaluation, for the specialised
// 3-64-64-64-3 network and for other shapes; weights from .npy arrays.
#include "rtlplan/ds/mlp.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

#include <cmath>

#include "ds_test_util.h"

namespace rtlplan::ds {
namespace {

Eigen::VectorXd Naive(const Mlp& mlp, const Eigen::VectorXd& x) {
  Eigen::VectorXd h = x;
  for (std::size_t k = 0; k < mlp.layers().size(); ++k) {
    const auto& l = mlp.layers()[k];
    h = l.weight.cast<double>() * h + l.bias.cast<double>();
    if (k + 1 < mlp.layers().size()) h = h.array().tanh();
  }
  return h;
}

void ExpectAgrees(const Mlp& mlp, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 200; ++t) {
    Eigen::VectorXd x(mlp.input_size());
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
    std::vector<float> in(x.size()), out(mlp.output_size());
    for (int i = 0; i < x.size(); ++i) in[i] = static_cast<float>(x[i]);
    mlp.Evaluate(in.data(), out.data());
    const Eigen::VectorXd want = Naive(mlp, x.cast<float>().cast<double>());
    for (int i = 0; i < want.size(); ++i)
      EXPECT_NEAR(out[i], want[i], 2e-5 * (1 + std::abs(want[i]))) << t << " " << i;
  }
}

TEST(Mlp, SpecialisedNetworkAgreesWithDoubleEvaluation) {
  const Mlp mlp = test::RandomMlp({3, 64, 64, 64, 3}, 1);
  EXPECT_TRUE(mlp.specialised());
  ExpectAgrees(mlp, 2);
  const Eigen::Vector3d x(0.4, -0.2, 0.1);
  EXPECT_LT((mlp.Evaluate3(x) - Naive(mlp, x.cast<float>().cast<double>())).norm(), 1e-4);
}

TEST(Mlp, OtherShapesUseTheGeneralPath) {
  for (const auto& sizes :
       std::vector<std::vector<int>>{{3, 32, 32, 3}, {7, 64, 64, 6}, {2, 128, 2}}) {
    const Mlp mlp = test::RandomMlp(sizes, 7);
    EXPECT_FALSE(mlp.specialised());
    EXPECT_EQ(mlp.sizes(), sizes);
    ExpectAgrees(mlp, 8);
  }
}

TEST(Mlp, ArraysRoundTripAndBadArraysAreRefused) {
  const Mlp mlp = test::RandomMlp({3, 64, 64, 64, 3}, 3);
  const std::vector<NpyArray> arrays = mlp.ToArrays();
  ASSERT_EQ(arrays.size(), 8u);
  EXPECT_EQ(arrays[0].ShapeString(), "(64, 3)");
  EXPECT_EQ(arrays[7].ShapeString(), "(3,)");
  // Byte for byte the size of the authors' 3-D .eqx models.
  EXPECT_EQ(WriteNpyStream(arrays).size(), 36108u);
  const auto back = Mlp::FromArrays(arrays, "m.npy");
  ASSERT_TRUE(back.ok());
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_EQ(back.value().layers()[k].weight, mlp.layers()[k].weight);

  auto expect_error = [&](std::vector<NpyArray> a, const std::string& what) {
    const auto r = Mlp::FromArrays(a, "bad.npy");
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_NE(r.diagnostics()[0].message.find(what), std::string::npos)
        << r.diagnostics()[0].message;
  };
  std::vector<NpyArray> odd = arrays;
  odd.pop_back();
  expect_error(odd, "expected weight/bias pairs");
  std::vector<NpyArray> mismatch = arrays;
  mismatch[3].shape = {63};
  mismatch[3].data.pop_back();
  expect_error(mismatch, "record 3");
  std::vector<NpyArray> nan = arrays;
  nan[2].data[5] = std::nan("");
  expect_error(nan, "weight (0, 5) is not a finite number");
  std::vector<NpyArray> huge = arrays;
  huge[3].data[2] = 3e38;  // finite, but float overflows to infinity in the first product
  expect_error(huge, "bias 2 is not a finite number of magnitude at most 1e4");
  std::vector<NpyArray> chain = arrays;
  chain[2].shape = {64, 32};
  chain[2].data.resize(64 * 32);
  expect_error(chain, "does not match the previous layer");
  RTLPLAN_EXPECT_THROW_MESSAGE(Mlp(std::vector<Mlp::Layer>{}), std::invalid_argument,
                               "condition '!layers_.empty()' failed");
}

}  // namespace
}  // namespace rtlplan::ds
