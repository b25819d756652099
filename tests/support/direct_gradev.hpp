#pragma once
// gradev written straight from its definition (allantools' gradev: the
// overlapping second differences whose inputs are all present, averaged
// over their count; NIST SP 1065 eq. 14 without gaps), in long double: the
// reference the library's and the CLI's gradev are held to.
#include <cmath>
#include <cstddef>
#include <vector>

namespace resotherm::test {

struct DirectGradev {
  double sigma;
  std::size_t terms;
};

// Phase (NaN = missing point): a term needs x_i, x_{i+m} and x_{i+2m}.
inline DirectGradev direct_phase_gradev(const std::vector<double>& x, double tau0, std::size_t m) {
  long double sum = 0;
  std::size_t terms = 0;
  for (std::size_t i = 0; i + 2 * m < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(x[i + m]) || std::isnan(x[i + 2 * m])) continue;
    const long double d = static_cast<long double>(x[i + 2 * m]) - 2 * static_cast<long double>(x[i + m]) + x[i];
    sum += d * d;
    ++terms;
  }
  return {static_cast<double>(std::sqrt(sum / (2 * terms)) / (m * static_cast<long double>(tau0))), terms};
}

// Rates (NaN = missing sample): a term is the difference of the means of
// y_i..y_{i+m−1} and y_{i+m}..y_{i+2m−1}, and needs all 2m of them.
inline DirectGradev direct_rate_gradev(const std::vector<double>& y, std::size_t m) {
  long double sum = 0;
  std::size_t terms = 0;
  for (std::size_t i = 0; i + 2 * m <= y.size(); ++i) {
    long double a = 0, b = 0;
    bool present = true;
    for (std::size_t k = 0; k < m; ++k) {
      present = present && !std::isnan(y[i + k]) && !std::isnan(y[i + m + k]);
      a += y[i + k];
      b += y[i + m + k];
    }
    if (!present) continue;
    const long double d = (b - a) / m;
    sum += d * d;
    ++terms;
  }
  return {static_cast<double>(std::sqrt(sum / (2 * terms))), terms};
}

}  // namespace resotherm::test
