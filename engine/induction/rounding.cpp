#include "engine/induction/rounding.hpp"

#include <algorithm>
#include <cmath>

namespace mpseq::induction {

std::vector<double> rounded(const std::vector<double>& p) {
  std::vector<double> out(p.size());
  if (p.size() == 1) return {1.0};
  std::size_t largest = 0;
  long total = 0;
  std::vector<long> units(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    units[k] = std::max(1L, std::lround(p[k] * 10000.0));
    if (p[k] > p[largest]) largest = k;
  }
  for (std::size_t k = 0; k < p.size(); ++k)
    if (k != largest) total += units[k];
  units[largest] = std::max(1L, 10000L - total);
  for (std::size_t k = 0; k < p.size(); ++k) out[k] = static_cast<double>(units[k]) / 10000.0;
  return out;
}

}  // namespace mpseq::induction
