#pragma once
// A point in a library's state space that may give only some dimensions (a stone position has
// no gripper value). Dimensions are indices into the library's `dims`, strictly increasing.
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace mpseq::primitives {

struct Point {
  std::vector<int> dims;        // which dimensions are given, ascending
  Eigen::VectorXd values;       // one value per given dimension
  std::optional<double> noise;  // the point's own observation variance, if any

  std::size_t size() const { return dims.size(); }
};

// The point of the given (dimension index, value) pairs, in whatever order they come (a JSON
// object's, a name list's): sorted by dimension, as `Point` keeps them.
Point point_from(std::vector<std::pair<int, double>> given);

// One shared point without dimensions (anywhere): the default of shared-point fields, so they are
// never null and defaulting one allocates nothing.
inline const std::shared_ptr<const Point>& no_point() {
  static const std::shared_ptr<const Point> empty = std::make_shared<const Point>();
  return empty;
}

// A Gaussian over the full state (all dimensions).
struct Gaussian {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

}  // namespace mpseq::primitives
