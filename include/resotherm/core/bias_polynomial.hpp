#pragma once
// Bias as a polynomial in temperature, q(T) = Σ cᵢ·Tⁱ (seed paper eq. (12)
// is the quadratic case; real units need orders 1–4). Fixed capacity so that
// firmware can hold it without allocation.
#include <cstddef>

#include "resotherm/core/polynomial.hpp"

namespace resotherm::core {

template <typename Scalar, std::size_t Capacity = 8>
struct BiasPolynomial {
  static_assert(Capacity >= 1, "a bias polynomial holds at least c0");
  static constexpr std::size_t capacity = Capacity;

  Scalar coefficients[Capacity]{};  // ascending plain powers: c0, c1·T, c2·T², ...
  std::size_t count = 0;            // coefficients in use (order + 1); 0 means q ≡ 0

  // q(T) by Horner's rule, in the rate's unit (°/h in the paper).
  constexpr Scalar operator()(Scalar temp_c) const noexcept {
    return evaluate_polynomial(coefficients, count, temp_c);
  }
  constexpr int order() const noexcept { return static_cast<int>(count) - 1; }
};

}  // namespace resotherm::core
