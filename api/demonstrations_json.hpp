#pragma once
// Demonstrations as the document POST /v1/libraries/learn and `mpseq learn --demos` read
// (docs/api.md § POST /v1/libraries/learn): the dimension names, the basis, and each demonstration's
// time stamps and points.
#include <string>
#include <vector>

#include "engine/primitives/learning.hpp"

namespace mpseq::api {

// {"dims", "basis": {"n"}, "demonstrations": [{"time", "points"}]} as compact text: a point is one
// sample's values in the order of `dims`.
std::string demonstrations_text(const std::vector<primitives::MovementRecording>& demonstrations,
                                const std::vector<std::string>& dims, int basis_functions);

}  // namespace mpseq::api
