#pragma once
/// @file fixed_eigen.hpp
/// Eigen for arreg: include this header instead of <Eigen/Core> / <Eigen/Dense> anywhere in firmware/ and in the
/// code that shares the firmware's scalar-generic math.
///
/// - `eigen_assert` is defined here, before Eigen is seen, so that it survives release builds (NDEBUG): a failed
///   Eigen assertion is a programmer error (wrong sizes, empty matrix) and stops the program with std::abort().
///   Including Eigen before this header is itself an error (checked below), since Eigen would then have bound its
///   own, NDEBUG-sensitive assert.
/// - `Eigen::NumTraits<Fixed<Rep, F>>` makes `Fixed<>` an Eigen scalar. Only fixed-size matrices are used with it
///   (EIGEN_NO_MALLOC is defined for firmware targets, so any dynamic allocation would abort). `sqrt`, `abs`,
///   `min`, `max` are the `arreg::` overloads of fixed.hpp, found by argument-dependent lookup from Eigen's
///   `numext::` wrappers and from the generic math (`using std::sqrt; sqrt(x);`).
/// - Constants come from `Scalar(0)`, `Scalar(1)` (the explicit integer constructor of Fixed<>).
/// Nothing here allocates; all of it is allowed in the frame loop.
#include <cstdlib>

#include "core/fixed.hpp"

#if defined(EIGEN_CORE_H)
#error "core/fixed_eigen.hpp must be included before any Eigen header (it defines eigen_assert)"
#endif

namespace arreg::detail {
/// Called by a failed eigen_assert: a programmer error (sizes), not bad input; never returns.
[[noreturn]] inline void eigenAssertFailed() { std::abort(); }
}  // namespace arreg::detail

#ifndef eigen_assert
#define eigen_assert(x)                                              \
  do {                                                               \
    if (!static_cast<bool>(x)) ::arreg::detail::eigenAssertFailed(); \
  } while (false)
#endif

#include <Eigen/Core>

namespace Eigen {

/// Fixed<Rep, F> as an Eigen scalar: real, signed, not an integer type for Eigen's purposes (division rounds to
/// nearest instead of truncating), no initialisation needed beyond the default (raw 0).
template <typename Rep, int F>
struct NumTraits<arreg::Fixed<Rep, F>> {
  using T = arreg::Fixed<Rep, F>;
  using Real = T;
  using NonInteger = T;
  using Nested = T;
  using Literal = T;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    // a 128-bit (int64 Rep) or 64-bit (int32 Rep) multiply plus a rounding shift
    MulCost = 3
  };
  static constexpr T epsilon() { return T::epsilon(); }
  /// Eigen's "approximately equal" tolerance (isApprox, rank decisions): 2^-(F/2) relative, i.e. about half the
  /// fraction bits, as Eigen uses sqrt(epsilon)-like figures for floating types.
  static constexpr T dummy_precision() { return T::fromRaw(typename T::rep(1) << (F - F / 2)); }
  static constexpr T highest() { return T::max(); }
  static constexpr T lowest() { return T::min(); }
  static constexpr int digits10() { return int((F * 301) / 1000); }
  static constexpr int digits() { return F; }
  static constexpr T infinity() { return T::max(); }
  static constexpr T quiet_NaN() { return T(); }
};

}  // namespace Eigen
