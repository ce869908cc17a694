#pragma once
// Operations on movement primitives (docs/api.md § POST /v1/libraries/{id}/primitives/{name}/condition
// and § POST /v1/libraries/learn), shared by the CLI (`mpseq condition`, `mpseq learn`) and the HTTP
// routes.
#include "api/handler.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::api {

// POST /v1/libraries/{id}/primitives/{name}/condition. params["name"] names the primitive; the body
// is {"points": [{"point": {..}, "phase"?: z, "noise"?: v}], "trajectory_samples"?: N,
// "options"?: {"k_sigma"?: k, "metric"?: "per_dimension" | "mahalanobis"}}. Each point is tested on
// the primitive as conditioned by the points before it (at its phase, or the most likely one) and
// then conditioned on. The answer: {"points": [{"phase", "reachable", "distance", "worst_dim"}],
// "weights": {"mean", "cov"} (ProMP) or "primitive": {..} (DMP, its library form), "trajectory"}.
Response handle_condition(const primitives::Library& library, const Request& request);

// POST /v1/libraries/learn (body: docs/api.md § POST /v1/libraries/learn), "type": "promp" (default)
// or "dmp"; query "type" and "n" override the body. The answer is one primitive in library form.
Response handle_learn(const Request& request);

}  // namespace mpseq::api
