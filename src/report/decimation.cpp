#include "resotherm/report/decimation.hpp"

#include <algorithm>

#include "resotherm/error.hpp"

namespace resotherm::report {

namespace {
void require_same_length(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw DataError("decimation: x and y differ in length");
}
}  // namespace

Envelope min_max_envelope(std::span<const double> x, std::span<const double> y, std::size_t buckets) {
  require_same_length(x, y);
  if (buckets == 0) throw RequestError("min_max_envelope: buckets must be at least 1");
  Envelope out;
  const std::size_t n = x.size();
  const std::size_t count = std::min(buckets, n);
  out.x.reserve(count);
  out.y_min.reserve(count);
  out.y_max.reserve(count);
  for (std::size_t b = 0; b < count; ++b) {
    // Bucket b covers [b·n/count, (b+1)·n/count): sizes differ by at most one.
    const std::size_t begin = b * n / count;
    const std::size_t end = (b + 1) * n / count;
    double sum_x = 0.0;
    double lo = y[begin];
    double hi = y[begin];
    for (std::size_t i = begin; i < end; ++i) {
      sum_x += x[i];
      lo = std::min(lo, y[i]);
      hi = std::max(hi, y[i]);
    }
    out.x.push_back(sum_x / static_cast<double>(end - begin));
    out.y_min.push_back(lo);
    out.y_max.push_back(hi);
  }
  return out;
}

Series block_averages(std::span<const double> x, std::span<const double> y, std::size_t m) {
  require_same_length(x, y);
  if (m == 0) throw RequestError("block_averages: m must be at least 1");
  Series out;
  const std::size_t windows = x.size() / m;
  out.x.reserve(windows);
  out.y.reserve(windows);
  for (std::size_t w = 0; w < windows; ++w) {
    double sum_x = 0.0;
    double sum_y = 0.0;
    for (std::size_t i = w * m; i < (w + 1) * m; ++i) {
      sum_x += x[i];
      sum_y += y[i];
    }
    out.x.push_back(sum_x / static_cast<double>(m));
    out.y.push_back(sum_y / static_cast<double>(m));
  }
  return out;
}

BlockAverager::BlockAverager(std::size_t m) : m_(m) {
  if (m == 0) throw RequestError("BlockAverager: m must be at least 1");
}

void BlockAverager::close_window() {
  const double n = static_cast<double>(m_);
  out_.x.push_back(sum_x_ / n);
  out_.y.push_back(sum_y_ / n);
  count_ = 0;
  sum_x_ = 0.0;
  sum_y_ = 0.0;
}

Series stride_sample(std::span<const double> x, std::span<const double> y, std::size_t max_points) {
  require_same_length(x, y);
  if (max_points == 0) throw RequestError("stride_sample: max_points must be at least 1");
  const std::size_t stride = (x.size() + max_points - 1) / max_points;
  Series out;
  for (std::size_t i = 0; i < x.size(); i += std::max<std::size_t>(stride, 1)) {
    out.x.push_back(x[i]);
    out.y.push_back(y[i]);
  }
  return out;
}

}  // namespace resotherm::report
