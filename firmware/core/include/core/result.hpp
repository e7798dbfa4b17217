#pragma once
/// @file result.hpp
/// Errors as values: `Result<T, E>` holds either a value or a module's error enum; `Status<E>` holds only the
/// outcome. Both are [[nodiscard]]; neither allocates. Allowed in the frame loop.
#include <type_traits>
#include <utility>

namespace arreg {

/// The outcome of a call that returns nothing: ok, or one error `E` (a small enum of the module).
template <typename E>
class [[nodiscard]] Status {
 public:
  static constexpr Status ok() { return Status(); }
  constexpr Status(E error) : ok_(false), error_(error) {}  // NOLINT: implicit from an error is the point
  constexpr bool isOk() const { return ok_; }
  constexpr explicit operator bool() const { return ok_; }
  /// The error; meaningful only when !isOk().
  constexpr E error() const { return error_; }

 private:
  constexpr Status() = default;
  bool ok_ = true;
  E error_{};
};

/// A value of type `T`, or one error `E`. `T` must be default-constructible (the error case keeps a default T).
template <typename T, typename E>
class [[nodiscard]] Result {
  static_assert(std::is_default_constructible_v<T>, "Result<T, E> keeps a default T in the error case");

 public:
  constexpr Result(T value) : value_(std::move(value)) {}   // NOLINT: implicit from a value is the point
  constexpr Result(E error) : ok_(false), error_(error) {}  // NOLINT
  constexpr bool isOk() const { return ok_; }
  constexpr explicit operator bool() const { return ok_; }
  /// The value; meaningful only when isOk().
  constexpr const T& value() const { return value_; }
  constexpr T& value() { return value_; }
  /// The error; meaningful only when !isOk().
  constexpr E error() const { return error_; }
  constexpr T valueOr(T fallback) const { return ok_ ? value_ : fallback; }

 private:
  T value_{};
  bool ok_ = true;
  E error_{};
};

}  // namespace arreg
