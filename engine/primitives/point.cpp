#include "point.hpp"

#include <algorithm>

namespace mpseq::primitives {

Point point_from(std::vector<std::pair<int, double>> given) {
  std::sort(given.begin(), given.end());
  Point p;
  p.dims.reserve(given.size());
  p.values.resize(static_cast<Eigen::Index>(given.size()));
  for (std::size_t i = 0; i < given.size(); ++i) {
    p.dims.push_back(given[i].first);
    p.values[static_cast<Eigen::Index>(i)] = given[i].second;
  }
  return p;
}

}  // namespace mpseq::primitives
