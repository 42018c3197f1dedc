#pragma once
// Helpers for the ds tests: a scratch directory and a random MLP.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "rtlplan/ds/mlp.h"

namespace rtlplan::ds::test {

// A fresh directory under the system temp dir, named after the running test.
inline std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (std::string("rtlplan_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// One .npy record: the header dict `dict` padded to a 64-byte boundary (and ended by '\n'
// when `newline`), then `data_bytes` zero bytes.
inline std::string NpyRecord(const std::string& dict, std::size_t data_bytes, bool newline = true) {
  std::string header = dict;
  header.append((64 - (10 + header.size() + (newline ? 1 : 0)) % 64) % 64, ' ');
  if (newline) header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  out.append(data_bytes, '\0');
  return out;
}

inline Mlp RandomMlp(std::vector<int> sizes, std::uint64_t seed, float scale = 0.3f) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::vector<Mlp::Layer> layers;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    Mlp::Layer l;
    l.weight.resize(sizes[k + 1], sizes[k]);
    l.bias.resize(sizes[k + 1]);
    const float s = scale / std::sqrt(static_cast<float>(sizes[k])) * 3.0f;
    for (int r = 0; r < sizes[k + 1]; ++r) {
      for (int c = 0; c < sizes[k]; ++c) l.weight(r, c) = s * n(rng);
      l.bias[r] = 0.1f * n(rng);
    }
    layers.push_back(std::move(l));
  }
  return Mlp(std::move(layers));
}

}  // namespace rtlplan::ds::test
