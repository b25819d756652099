#include "resotherm/analysis/all_tau_sums.hpp"

#include <fftw3.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <complex>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

// FFTW's planner is not thread-safe; executing a plan is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwFree {
  void operator()(void* p) const noexcept { fftw_free(p); }
};
using RealBuffer = std::unique_ptr<double[], FftwFree>;
using ComplexBuffer = std::unique_ptr<fftw_complex[], FftwFree>;

RealBuffer real_buffer(std::size_t n) { return RealBuffer(fftw_alloc_real(n)); }
ComplexBuffer complex_buffer(std::size_t n) { return ComplexBuffer(fftw_alloc_complex(n)); }

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p *= 2;
  return p;
}

// Real cross-correlations r[t] = Σ_j u[j]·v[j+t] by FFT, plans cached per size.
class Correlator {
 public:
  ~Correlator() {
    std::lock_guard lock(planner_mutex());
    for (auto& [n, p] : plans_) {
      fftw_destroy_plan(p.forward);
      fftw_destroy_plan(p.inverse);
    }
  }

  // r[t] for t = 0..lags-1; u[0..nu), v[0..nv) (zero beyond).
  void correlate(const double* u, std::size_t nu, const double* v, std::size_t nv, std::size_t lags,
                 double* r) {
    const std::size_t n = next_pow2(nu + lags);  // no wrap-around for t < lags
    const Plans& p = plans(n);
    RealBuffer bu = real_buffer(n), bv = real_buffer(n);
    ComplexBuffer fu = complex_buffer(n / 2 + 1), fv = complex_buffer(n / 2 + 1);
    std::fill(bu.get(), bu.get() + n, 0.0);
    std::fill(bv.get(), bv.get() + n, 0.0);
    std::copy(u, u + nu, bu.get());
    const std::size_t used_v = std::min(nv, nu + lags);  // v beyond j + t never meets u
    std::copy(v, v + used_v, bv.get());
    fftw_execute_dft_r2c(p.forward, bu.get(), fu.get());
    fftw_execute_dft_r2c(p.forward, bv.get(), fv.get());
    for (std::size_t k = 0; k <= n / 2; ++k) {
      // conj(U)·V: the correlation, not the convolution.
      const double re = fu[k][0] * fv[k][0] + fu[k][1] * fv[k][1];
      const double im = fu[k][0] * fv[k][1] - fu[k][1] * fv[k][0];
      fv[k][0] = re;
      fv[k][1] = im;
    }
    fftw_execute_dft_c2r(p.inverse, fv.get(), bu.get());
    const double scale = 1.0 / static_cast<double>(n);
    for (std::size_t t = 0; t < lags; ++t) r[t] = bu[t] * scale;
  }

 private:
  struct Plans {
    fftw_plan forward;
    fftw_plan inverse;
  };
  const Plans& plans(std::size_t n) {
    auto it = plans_.find(n);
    if (it != plans_.end()) return it->second;
    std::lock_guard lock(planner_mutex());
    RealBuffer r = real_buffer(n);
    ComplexBuffer c = complex_buffer(n / 2 + 1);
    const int ni = static_cast<int>(n);
    Plans p{fftw_plan_dft_r2c_1d(ni, r.get(), c.get(), FFTW_ESTIMATE),
            fftw_plan_dft_c2r_1d(ni, c.get(), r.get(), FFTW_ESTIMATE)};
    if (p.forward == nullptr || p.inverse == nullptr) throw Error("all_tau_difference_sums: FFTW planning failed");
    return plans_.emplace(n, p).first->second;
  }
  std::map<std::size_t, Plans> plans_;
};

// Head lag products H(m) = Σ_{j<p·m} x[j]·x[j+q·m] for m = 0..m_max, by
// divide and conquer on m: for m in the upper half [h, T) of a node the
// terms j < p·h are one cross-correlation, the rest (p·h ≤ j < p·m) a node
// of the same form on shifted arrays. O(L log² L).
class HeadSums {
 public:
  HeadSums(std::span<const double> x, std::size_t p, std::size_t q, Correlator& fft)
      : x_(x), p_(p), q_(q), fft_(fft) {}

  std::vector<double> run(std::size_t m_max) {
    out_.assign(m_max + 1, 0.0);
    solve(0, 0, 0, m_max + 1);
    return std::move(out_);
  }

 private:
  static constexpr std::size_t base = 256;

  double at(std::size_t i) const { return i < x_.size() ? x_[i] : 0.0; }

  // out[t0 + t] += Σ_{j<p·t} x[a+j]·x[b+j+q·t], t = 0..T-1.
  void solve(std::size_t a, std::size_t b, std::size_t t0, std::size_t T) {
    if (a >= x_.size() || b >= x_.size()) return;  // all terms are zero
    if (T <= base) {
      for (std::size_t t = 1; t < T; ++t) {
        double s = 0.0;
        for (std::size_t j = 0; j < p_ * t; ++j) s += at(a + j) * at(b + j + q_ * t);
        out_[t0 + t] += s;
      }
      return;
    }
    const std::size_t h = T / 2;
    solve(a, b, t0, h);
    // Upper half, j < p·h: r(t') = Σ_{j<p·h} x[a+j]·x[b+q·h+j+q·t'].
    const std::size_t nu = std::min(p_ * h, x_.size() - a);
    const std::size_t vb = b + q_ * h;
    if (vb < x_.size()) {
      const std::size_t lags = q_ * (T - h - 1) + 1;
      const std::size_t nv = x_.size() - vb;
      corr_.resize(lags);
      fft_.correlate(x_.data() + a, nu, x_.data() + vb, nv, lags, corr_.data());
      for (std::size_t t = 0; t < T - h; ++t) out_[t0 + h + t] += corr_[q_ * t];
    }
    solve(a + p_ * h, b + p_ * h + q_ * h, t0 + h, T - h);
  }

  std::span<const double> x_;
  std::size_t p_, q_;
  Correlator& fft_;
  std::vector<double> out_;
  std::vector<double> corr_;
};

}  // namespace

std::vector<double> all_tau_difference_sums(std::span<const double> a, std::span<const double> c,
                                            std::size_t m_max) {
  const std::size_t L = a.size();
  const std::size_t K = c.size() - 1;
  if (c.size() < 2) throw RequestError("all_tau_difference_sums: need at least 2 coefficients");
  if (K * m_max > L - 1 || L == 0) throw DataError("all_tau_difference_sums: m_max too large");
  std::vector<double> q(m_max + 1, 0.0);
  if (m_max == 0) return q;

  // Window sums of a² from long-double prefix sums.
  std::vector<long double> sq(L + 1, 0.0L);
  for (std::size_t i = 0; i < L; ++i) sq[i + 1] = sq[i] + static_cast<long double>(a[i]) * a[i];

  // Full-range lag products R(l) = Σ_{j=0}^{L-1-l} a[j]·a[j+l], l ≤ K·m_max,
  // and the heads (on a) and tails (heads of the reversed a) that the ranges
  // leave out: independent jobs, spread over two threads (own FFT plans each).
  std::vector<double> full(K * m_max + 1);
  std::vector<double> reversed(a.rbegin(), a.rend());
  struct Job {
    bool tail;
    std::size_t p, q;
    std::vector<double> sums;
  };
  std::vector<Job> jobs;
  auto want = [&](bool is_tail, std::size_t hp, std::size_t hq) {
    for (const Job& j : jobs)
      if (j.tail == is_tail && j.p == hp && j.q == hq) return;
    jobs.push_back({is_tail, hp, hq, {}});
  };
  for (std::size_t k = 0; k <= K; ++k)
    for (std::size_t k2 = k + 1; k2 <= K; ++k2) {
      if (k > 0) want(false, k, k2 - k);
      if (K - k2 > 0) want(true, K - k2, k2 - k);
    }
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    Correlator fft;
    for (std::size_t i; (i = next.fetch_add(1)) <= jobs.size();) {
      if (i == jobs.size()) {
        fft.correlate(a.data(), L, a.data(), L, full.size(), full.data());
        continue;
      }
      Job& j = jobs[i];
      j.sums = HeadSums(j.tail ? std::span<const double>(reversed) : a, j.p, j.q, fft).run(m_max);
    }
  };
  std::thread helper(worker);
  worker();
  helper.join();
  auto find = [&](bool is_tail, std::size_t hp, std::size_t hq) -> const std::vector<double>& {
    for (const Job& j : jobs)
      if (j.tail == is_tail && j.p == hp && j.q == hq) return j.sums;
    throw std::logic_error("all_tau_difference_sums: missing lag products");
  };
  std::map<std::pair<std::size_t, std::size_t>, const std::vector<double>*> head, tail;
  for (const Job& j : jobs) (j.tail ? tail : head)[{j.p, j.q}] = &find(j.tail, j.p, j.q);

  for (std::size_t m = 1; m <= m_max; ++m) {
    const std::size_t n = L - K * m;
    long double total = 0.0L;
    for (std::size_t k = 0; k <= K; ++k)
      total += static_cast<long double>(c[k]) * c[k] * (sq[k * m + n] - sq[k * m]);
    for (std::size_t k = 0; k <= K; ++k)
      for (std::size_t k2 = k + 1; k2 <= K; ++k2) {
        const std::size_t lag = k2 - k;
        long double cross = full[lag * m];
        if (k > 0) cross -= (*head[{k, lag}])[m];
        if (K - k2 > 0) cross -= (*tail[{K - k2, lag}])[m];
        total += 2.0L * c[k] * c[k2] * cross;
      }
    q[m] = static_cast<double>(total);
  }
  return q;
}

}  // namespace resotherm::analysis
