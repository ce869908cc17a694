#include "reaching_demonstrations.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mpseq::testing {

std::vector<primitives::MovementRecording> reaching_demonstrations(Random& rng, int count) {
  std::vector<primitives::MovementRecording> demos;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d a(0.1 * rng.normal(), 0.1 * rng.normal());
    const Eigen::Vector2d b(1.0 + 0.1 * rng.normal(), 0.5 + 0.1 * rng.normal());
    const int t = 80 + static_cast<int>(rng.below(40));
    primitives::MovementRecording d;
    d.points.resize(t, 2);
    for (int i = 0; i < t; ++i) {
      const double z = static_cast<double>(i) / (t - 1);
      const double s = 10 * std::pow(z, 3) - 15 * std::pow(z, 4) + 6 * std::pow(z, 5);
      d.points.row(i) = (a + s * (b - a)).transpose();
      d.points(i, 1) += 0.3 * std::sin(M_PI * z);
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

std::shared_ptr<const primitives::DMP> learned_dmp() {
  Random rng(51);
  primitives::LearnOptions options;
  options.basis.n = 20;
  auto dmp = primitives::learn_dmp(reaching_demonstrations(rng, 8), 2, options);
  EXPECT_TRUE(dmp.has_value()) << (dmp ? "" : dmp.error().message);
  return dmp.value();
}

}  // namespace mpseq::testing
