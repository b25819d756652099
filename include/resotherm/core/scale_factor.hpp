#pragma once
// Scale factor against the thermometer variable (docs/model-format.md):
//   SF(x) = 1 + 1e-6·Σ sᵢ·xⁱ,  sᵢ in ppm/°Cⁱ (ppm/Hzⁱ for kind "none").
// count == 0 means SF ≡ 1. Fixed capacity, no allocation.
#include <cstddef>

namespace resotherm::core {

template <typename Scalar, std::size_t Capacity = 4>
struct ScaleFactorPolynomial {
  static_assert(Capacity >= 1, "a scale-factor polynomial holds at least s0");
  static constexpr std::size_t capacity = Capacity;

  Scalar coefficients_ppm[Capacity]{};  // ascending plain powers: s0, s1·x, s2·x², ... (ppm)
  std::size_t count = 0;                // in use; 0: SF ≡ 1

  // The deviation from 1 in ppm, by Horner's rule.
  constexpr Scalar ppm(Scalar x) const noexcept {
    Scalar s{};
    for (std::size_t i = count; i-- > 0;) s = s * x + coefficients_ppm[i];
    return s;
  }
  constexpr Scalar operator()(Scalar x) const noexcept { return Scalar(1) + Scalar(1e-6) * ppm(x); }
};

}  // namespace resotherm::core
