#include "engine/induction/rounding.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mpseq::induction {

std::vector<double> rounded(const std::vector<double>& p) {
  if (p.size() == 1) return {1.0};
  // Four decimals, and more where there are so many alternatives that four could not give each at
  // least one unit: every alternative keeps a probability above zero and the sum is exact.
  long scale = 10000;
  while (scale < 100 * static_cast<long>(p.size())) scale *= 10;
  const double total = std::accumulate(p.begin(), p.end(), 0.0);
  std::vector<long> units(p.size());
  std::vector<double> remainder(p.size());
  long sum = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double x = total > 0.0 ? p[k] / total * static_cast<double>(scale) : static_cast<double>(scale) / static_cast<double>(p.size());
    units[k] = std::max(1L, static_cast<long>(std::floor(x)));
    remainder[k] = x - std::floor(x);
    sum += units[k];
  }
  // Largest remainders first get the units left over (ties by position, so the same everywhere);
  // when the floor of one was raised to a unit, the largest give it back.
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  for (std::size_t k = 0; sum < scale; k = (k + 1) % order.size(), ++sum) ++units[order[k]];
  while (sum > scale) {
    const auto largest = static_cast<std::size_t>(std::max_element(units.begin(), units.end()) - units.begin());
    --units[largest];
    --sum;
  }
  std::vector<double> out(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) out[k] = static_cast<double>(units[k]) / static_cast<double>(scale);
  return out;
}

}  // namespace mpseq::induction
