#include "resotherm/analysis/tau_grid.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

double parse_double(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v))
    throw RequestError(fmt::format("taus: '{}' is not a number", text));
  return v;
}

void push_if_new(std::vector<std::size_t>& m, std::size_t v) {
  if (m.empty() || m.back() < v) m.push_back(v);
}

// Thêo1's τ is 0.75·m·τ0 (theo1.hpp), the others' m·τ0.
double grid_step(Statistic stat, double tau0_s) { return stat == Statistic::theo1 ? 0.75 * tau0_s : tau0_s; }

// The nearest whole number, half-way ties to even as numpy.round, which
// allantools rounds τ/τ0 with (2.5·τ0: m = 2; 0.5·τ0: none).
double round_half_even(double x) {
  return std::abs(x - std::trunc(x)) == 0.5 ? 2.0 * std::round(x / 2.0) : std::round(x);
}

}  // namespace

TauSpec parse_tau_spec(std::string_view text) {
  TauSpec spec;
  if (text == "octave") return spec;
  if (text == "decade") { spec.grid = TauGrid::decade; return spec; }
  if (text == "all") { spec.grid = TauGrid::all; return spec; }
  if (text.substr(0, 5) == "dense") {
    spec.grid = TauGrid::dense;
    if (text.size() == 5) return spec;
    if (text[5] != ':') throw RequestError(fmt::format("taus: expected dense or dense:N, got '{}'", text));
    const double n = parse_double(text.substr(6));
    if (n < 1 || n > 1000 || n != std::floor(n))
      throw RequestError("taus: dense:N needs a whole N from 1 to 1000 per decade");
    spec.per_decade = static_cast<int>(n);
    return spec;
  }
  spec.grid = TauGrid::list;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const double tau = parse_double(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
    if (!(tau > 0)) throw RequestError("taus: tau must be > 0 s");
    spec.tau_s.push_back(tau);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return spec;
}

std::size_t n_terms(Statistic stat, std::size_t n, std::size_t m, Reach reach) noexcept {
  if (m == 0) return 0;
  const bool extended = reach == Reach::extended;
  switch (stat) {
    case Statistic::adev: return n / m >= 2 ? n / m - 1 : 0;
    case Statistic::oadev: return n + 1 > 2 * m ? n + 1 - 2 * m : 0;
    case Statistic::mdev:
    case Statistic::tdev: return n + 2 > 3 * m ? n + 2 - 3 * m : 0;
    case Statistic::hdev: return n / m >= 3 ? n / m - 2 : 0;
    case Statistic::ohdev: return n + 1 > 3 * m ? n + 1 - 3 * m : 0;
    case Statistic::pdev: return n + 1 > 2 * m ? n + 1 - 2 * m : 0;
    case Statistic::mtie:
    case Statistic::tierms: return n + 1 > m ? n + 1 - m : 0;
    case Statistic::totdev:  // every interior phase point (eq. (25))
      return n >= 2 && (extended ? m <= n : 2 * m <= n) ? n - 1 : 0;
    case Statistic::mtotdev:
    case Statistic::ttotdev: return n + 2 > 3 * m ? n + 2 - 3 * m : 0;  // 3m-point phase subsequences
    case Statistic::htotdev: return n + 1 > 3 * m ? n + 1 - 3 * m : 0;  // 3m-point rate subsequences
    case Statistic::theo1: return m % 2 == 0 && m >= (extended ? 2 : 10) && m <= n ? (n + 1 - m) * (m / 2) : 0;
    case Statistic::gradev: return n + 1 > 2 * m ? n + 1 - 2 * m : 0;  // gap-free: oadev's
  }
  return 0;
}

std::size_t max_averaging_factor(Statistic stat, std::size_t n, Reach reach) noexcept {
  const bool extended = reach == Reach::extended;
  switch (stat) {
    case Statistic::adev:
    case Statistic::oadev:
    case Statistic::gradev: return n / 2;
    case Statistic::mdev:
    case Statistic::tdev: return (n + 1) / 3;
    case Statistic::hdev:
    case Statistic::ohdev: return n / 3;
    case Statistic::pdev: return n / 2;
    case Statistic::mtie:
    case Statistic::tierms: return n;
    case Statistic::totdev: return n >= 2 ? (extended ? n : n / 2) : 0;
    case Statistic::mtotdev:
    case Statistic::ttotdev: return (n + 1) / 3;
    case Statistic::htotdev: return n / 3;
    case Statistic::theo1: return n >= (extended ? 2 : 10) ? n - n % 2 : 0;
  }
  return 0;
}

std::size_t grid_limit(Statistic stat, std::size_t n) noexcept {
  // The total family and Thêo1 are made for the long τ: their grids go as
  // far as they are defined (Stable32's tables do: PHASE.DAT's totdev and
  // mtotdev octave tables end at m = 256 of N = 1000).
  if (stat == Statistic::totdev || stat == Statistic::mtotdev || stat == Statistic::ttotdev ||
      stat == Statistic::htotdev || stat == Statistic::theo1)
    return max_averaging_factor(stat, n);
  return std::min(std::max<std::size_t>(n / 4, 1), max_averaging_factor(stat, n));
}

std::vector<std::size_t> averaging_factors(const TauSpec& spec, Statistic stat, std::size_t n,
                                           double tau0_s) {
  std::vector<std::size_t> m;
  const std::size_t limit = grid_limit(stat, n);
  if (max_averaging_factor(stat, n) == 0)
    throw DataError(fmt::format("too few samples ({}) for {}", n, name(stat)));
  switch (spec.grid) {
    case TauGrid::octave:
      for (std::size_t v = 1; v <= limit; v *= 2) m.push_back(v);
      break;
    case TauGrid::decade:
      for (std::size_t d = 1; d <= limit; d *= 10)
        for (std::size_t f : {1, 2, 4})
          if (f * d <= limit) m.push_back(f * d);
      break;
    case TauGrid::dense: {
      if (spec.per_decade < 1) throw RequestError("taus: dense needs at least 1 point per decade");
      for (int k = 0;; ++k) {
        const double v = std::round(std::pow(10.0, static_cast<double>(k) / spec.per_decade));
        if (v > static_cast<double>(limit)) break;
        push_if_new(m, static_cast<std::size_t>(v));
      }
      break;
    }
    case TauGrid::all:
      m.resize(limit);
      for (std::size_t i = 0; i < limit; ++i) m[i] = i + 1;
      break;
    case TauGrid::list: {
      for (double tau : spec.tau_s) {
        const double r = round_half_even(tau / grid_step(stat, tau0_s));
        if (r < 1)
          throw DataError(fmt::format("tau {:f} s is at most half of {} = {:f} s: no averaging factor", tau,
                                      stat == Statistic::theo1 ? "0.75 * tau0" : "tau0",
                                      stat == Statistic::theo1 ? 0.75 * tau0_s : tau0_s));
        if (stat == Statistic::theo1 && (r < 10 || std::fmod(r, 2.0) != 0))
          throw DataError(fmt::format("tau {:f} s is not 0.75 * m * tau0 with m even and >= 10 (theo1)", tau));
        if (r > static_cast<double>(max_averaging_factor(stat, n)))
          throw DataError(fmt::format("tau {:f} s needs more than the {} samples there are for {}", tau, n, name(stat)));
        m.push_back(static_cast<std::size_t>(r));
      }
      std::sort(m.begin(), m.end());
      m.erase(std::unique(m.begin(), m.end()), m.end());
      break;
    }
  }
  if (stat == Statistic::theo1 && spec.grid != TauGrid::list) {
    // The generated grids at Thêo1's own factors: even, from 10 (SP 1065 §5.2.15).
    std::vector<std::size_t> even;
    if (spec.grid == TauGrid::all)
      for (std::size_t v = 10; v <= limit; v += 2) even.push_back(v);
    else
      for (std::size_t v : m) {
        const std::size_t e = v + v % 2;
        if (e >= 10 && e <= limit && (even.empty() || even.back() < e)) even.push_back(e);
      }
    m = std::move(even);
  }
  return m;
}

std::vector<RoundedTau> off_grid_taus(const TauSpec& spec, Statistic stat, double tau0_s) {
  std::vector<RoundedTau> out;
  if (spec.grid != TauGrid::list) return out;
  const double step = grid_step(stat, tau0_s);
  for (double tau : spec.tau_s) {
    const double ratio = tau / step, r = round_half_even(ratio);
    if (r >= 1 && std::abs(ratio - r) > 1e-6 * r) out.push_back({tau, r * step});
  }
  return out;
}

}  // namespace resotherm::analysis
