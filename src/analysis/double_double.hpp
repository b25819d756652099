#pragma once
// Internal to the analysis module: sums and products in two doubles, for
// the lag-product sums whose expanded squares cancel (theo1_lag_sums.hpp,
// subsequence_lag_sums.hpp). Ogita, Rump and Oishi, "Accurate sum and dot
// product", SIAM J. Sci. Comput. 26, 2005 (Dot2: every add and product an
// error-free transform, the errors gathered in a second double).
#include <cmath>
#include <cstdint>

namespace resotherm::analysis::detail {

// hi + lo, lo not normalised (Dot2's running sums: the errors of the his
// gathered in lo).
struct Dd {
  double hi = 0.0, lo = 0.0;
};

inline Dd two_sum(double a, double b) {  // s + e = a + b exactly (Knuth)
  const double s = a + b, bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
inline Dd operator+(Dd x, Dd y) {
  Dd s = two_sum(x.hi, y.hi);
  s.lo += x.lo + y.lo;
  return s;
}
// hi + lo += x + x_lo, in place (a running Dot2 sum kept in two registers).
inline void add_to(double& hi, double& lo, double x, double x_lo) {
  const double s = hi + x, bb = s - hi;
  lo += ((hi - (s - bb)) + (x - bb)) + x_lo;
  hi = s;
}
inline Dd operator-(Dd x, Dd y) { return x + Dd{-y.hi, -y.lo}; }
inline Dd operator*(Dd x, Dd w) {  // the his' product exact (TwoProduct by fma), the rest in double
  const double p = x.hi * w.hi;
  return {p, std::fma(x.hi, w.hi, -p) + (x.hi * w.lo + x.lo * w.hi)};
}
inline Dd twice(Dd x) { return {2 * x.hi, 2 * x.lo}; }
inline Dd reciprocal(double k) {  // 1/k to twice the precision
  const double r = 1.0 / k;
  return {r, std::fma(-r, k, 1.0) / k};
}
inline Dd exact(std::int64_t k) {  // k in two doubles, exactly
  const double hi = static_cast<double>(k);
  return {hi, static_cast<double>(k - static_cast<std::int64_t>(hi))};
}
inline long double to_long_double(Dd x) { return static_cast<long double>(x.hi) + static_cast<long double>(x.lo); }

}  // namespace resotherm::analysis::detail
