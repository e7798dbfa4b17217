#pragma once
/// @file scalar.hpp
/// Square root and magnitude for scalar-generic code (pose, fusion): Fixed<>'s own by argument-dependent lookup,
/// the standard library's for the reference scalar the tests instantiate. Header only; no state.
#include <cmath>

namespace arreg {

template <typename S>
S sqrtOf(S v) {
  using std::sqrt;
  return sqrt(v);
}

template <typename S>
S absOf(S v) {
  using std::abs;
  return abs(v);
}

}  // namespace arreg
