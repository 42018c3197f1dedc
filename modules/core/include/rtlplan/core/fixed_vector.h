#pragma once
/// @file
/// `FixedVector<T, N>`: a vector with inline storage for at most N elements,
/// for the real-time paths (docs/style.md §4), where `std::vector::push_back` is banned.
///
/// Capacity is fixed at compile time; size changes at run time. `push_back`
/// past capacity is a programming error caught by RTLPLAN_DEMAND (it would
/// otherwise overwrite memory); `try_push_back` returns false instead.
///
/// Allocates: never.  Throws: never.

#include <array>
#include <cstddef>
#include <initializer_list>
#include <type_traits>
#include <utility>

#include "rtlplan/core/error.h"

namespace rtlplan {

template <class T, std::size_t N>
class FixedVector {
  static_assert(std::is_default_constructible_v<T>, "FixedVector stores default-constructed T");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  constexpr FixedVector() = default;
  constexpr FixedVector(std::initializer_list<T> init) {
    RTLPLAN_DEMAND(init.size() <= N);
    for (const T& v : init) data_[size_++] = v;
  }

  static constexpr std::size_t capacity() noexcept { return N; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr bool full() const noexcept { return size_ == N; }

  constexpr T& operator[](std::size_t i) noexcept {
    RTLPLAN_DASSERT(i < size_);
    return data_[i];
  }
  constexpr const T& operator[](std::size_t i) const noexcept {
    RTLPLAN_DASSERT(i < size_);
    return data_[i];
  }
  constexpr T& back() noexcept { return data_[size_ - 1]; }
  constexpr const T& back() const noexcept { return data_[size_ - 1]; }

  constexpr T* begin() noexcept { return data_.data(); }
  constexpr T* end() noexcept { return data_.data() + size_; }
  constexpr const T* begin() const noexcept { return data_.data(); }
  constexpr const T* end() const noexcept { return data_.data() + size_; }

  /// Appends `v`; capacity overflow is an invariant violation.
  constexpr void push_back(const T& v) noexcept {
    RTLPLAN_DEMAND(size_ < N);
    data_[size_++] = v;
  }
  /// Appends `v` if there is room; returns whether it did.
  constexpr bool try_push_back(const T& v) noexcept {
    if (size_ == N) return false;
    data_[size_++] = v;
    return true;
  }
  constexpr void pop_back() noexcept {
    RTLPLAN_DASSERT(size_ > 0);
    --size_;
  }
  constexpr void clear() noexcept { size_ = 0; }
  /// Grows with default values or shrinks; `n` must not exceed N.
  constexpr void resize(std::size_t n) noexcept {
    RTLPLAN_DEMAND(n <= N);
    for (std::size_t i = size_; i < n; ++i) data_[i] = T{};
    size_ = n;
  }

  friend constexpr bool operator==(const FixedVector& a, const FixedVector& b) noexcept {
    if (a.size_ != b.size_) return false;
    for (std::size_t i = 0; i < a.size_; ++i) {
      if (!(a.data_[i] == b.data_[i])) return false;
    }
    return true;
  }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

}  // namespace rtlplan
