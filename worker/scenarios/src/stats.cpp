#include "furrow/scenarios/stats.h"

#include <cmath>
#include <vector>

namespace furrow::scenarios {

Stat block_stat(std::span<const double> v, int blocks) {
  Stat s;
  const std::size_t n = v.size();
  if (n == 0) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(n);
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  const std::size_t nb = blocks > 0 ? static_cast<std::size_t>(blocks) : 0;
  if (nb < 2 || n < 2 * nb) {
    s.standard_error = s.sd / std::sqrt(static_cast<double>(n));
    s.blocks = 1;
    return s;
  }
  const std::size_t per = n / nb;
  std::vector<double> means(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t i = 0; i < per; ++i) means[b] += v[b * per + i];
    means[b] /= static_cast<double>(per);
  }
  double m = 0;
  for (double x : means) m += x;
  m /= static_cast<double>(nb);
  double sb = 0;
  for (double x : means) sb += (x - m) * (x - m);
  sb = std::sqrt(sb / static_cast<double>(nb - 1));
  s.standard_error = sb / std::sqrt(static_cast<double>(nb));
  s.blocks = static_cast<int>(nb);
  return s;
}

}  // namespace furrow::scenarios
