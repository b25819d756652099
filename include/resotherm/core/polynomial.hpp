#pragma once
// Σ cᵢ·xⁱ by Horner's rule, ascending plain powers: the one polynomial
// evaluation of the project (bias, scale factor, fits, figures). Header-only,
// no allocation, float or double.
#include <cstddef>

namespace resotherm::core {

template <typename Scalar>
constexpr Scalar evaluate_polynomial(const Scalar* coefficients, std::size_t count, Scalar x) noexcept {
  Scalar v{};
  for (std::size_t i = count; i-- > 0;) v = v * x + coefficients[i];
  return v;
}

}  // namespace resotherm::core
