#pragma once
// Real ProMPs built in code for tests and benchmarks: per dimension a mean running smoothly from
// `from` to `to`, and a weight covariance that gives the chosen spread at the start and at the end.
#include <memory>
#include <vector>

#include "engine/primitives/promp.hpp"

namespace mpseq::testing {

struct DimensionSpec {
  double from = 0.0;
  double to = 0.0;
  double sd_start = 0.05;  // standard deviation at phase 0
  double sd_end = 0.05;    // at phase 1 (ignored when rigid)
  // Rigid: the whole trajectory shifts as one (start and end move together, sd_start everywhere).
  // Otherwise start and end vary independently, so conditioning the start leaves the end's spread.
  bool rigid = false;
  double drift = 0.0;  // rigid only: extra spread at the end, so the end varies around start + (to − from)
  double arc = 0.0;    // added to the mean as arc·4z(1−z): a lift in the middle (0 at both ends)
};

std::shared_ptr<const primitives::ProMP> make_promp(const std::vector<DimensionSpec>& dims, int basis_n = 10,
                                                    double noise = 1e-6);

}  // namespace mpseq::testing
