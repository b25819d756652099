#pragma once
// The binomial coefficient C(n, k) = n! / (k!·(n − k)!) as a floating-point
// number, by the product Π_{i=1..k} (n − k + i)/i (exact for every C(n, k)
// below 2^53 in double). Used for the plain-power expansion of ((x − c)/s)^k
// and for the weights of d-th differences. Header-only, no allocation, no
// exceptions.

namespace resotherm::core {

// 0 ≤ k ≤ n.
template <typename Real = double>
constexpr Real binomial(int n, int k) noexcept {
  Real c = 1;
  for (int i = 1; i <= k; ++i) c = c * static_cast<Real>(n - k + i) / static_cast<Real>(i);
  return c;
}

}  // namespace resotherm::core
