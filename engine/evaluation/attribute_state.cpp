#include "engine/evaluation/attribute_state.hpp"

namespace mpseq::evaluation {

AttributeState AttributeState::initial(const Request& request) {
  AttributeState state;
  state.transition = std::make_shared<const primitives::Point>(request.transition);
  state.targets_used = std::make_shared<const std::vector<std::uint32_t>>(request.targets.size(), 0);
  return state;
}

void AttributeState::consume_target(std::size_t key) {
  auto counts = std::make_shared<std::vector<std::uint32_t>>(*targets_used);
  ++(*counts)[key];
  targets_used = std::move(counts);
}

AttributeSummary AttributeState::summary(const Request& request) const {
  AttributeSummary s;
  s.transition = transition;
  s.viapoints_left = static_cast<std::uint32_t>(request.viapoints.size()) - viapoints_used;
  s.targets_left.resize(request.targets.size());
  for (std::size_t i = 0; i < request.targets.size(); ++i)
    s.targets_left[i] = static_cast<std::uint32_t>(request.targets[i].points.size()) - (*targets_used)[i];
  return s;
}

primitives::Point full_point(const Eigen::VectorXd& state) {
  primitives::Point p;
  p.dims.resize(static_cast<std::size_t>(state.size()));
  for (Eigen::Index i = 0; i < state.size(); ++i) p.dims[static_cast<std::size_t>(i)] = static_cast<int>(i);
  p.values = state;
  return p;
}

}  // namespace mpseq::evaluation
