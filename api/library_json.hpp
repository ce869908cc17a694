#pragma once
// JSON <-> primitive libraries (docs/primitives.md § The library JSON form, § Points; trajectories).
// Validation reports every problem with the JSON pointer of the field at fault.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/core/expected.hpp"
#include "engine/primitives/library.hpp"
#include "engine/primitives/point.hpp"
#include "engine/primitives/primitive.hpp"

namespace mpseq::api {

// A validated library: finite numbers, matching sizes, symmetric PSD covariances (by factorisation),
// a basis primitives::basis_problems allows, non-negative noise, known and unique dimension names, at
// most primitives::limits::kMaxDims dimensions and kMaxPrimitives primitives. The model as read: not
// prepared, without a content id.
Expected<primitives::Library> library_model_from_json(const nlohmann::json& json);
// The same library as loaded: prepared (engine/primitives/preparation.hpp) under its content id.
Expected<std::shared_ptr<const primitives::Library>> library_from_json(const nlohmann::json& json);

// The canonical form: keys sorted, noise a number when equal for every dimension, else one per dimension.
nlohmann::json library_to_json(const primitives::Library& library);
// The canonical form as compact text (what the store keeps): byte for byte what dump() writes of
// library_to_json's tree, written without building it. The library's content id: the SHA-256 (hex)
// of that text, the id the store keeps the library under.
std::string canonical_library_text(const primitives::Library& library);
std::string library_content_id(const primitives::Library& library);

// One primitive (ProMP or DMP) in library form over `dims`; `pointer` locates it in error messages.
Expected<primitives::PrimitivePtr> primitive_from_json(const nlohmann::json& json,
                                                       const std::vector<std::string>& dims,
                                                       const std::string& pointer);
nlohmann::json primitive_to_json(const primitives::Primitive& primitive);

// A point: an object from dimension name to finite number. Unknown names and non-numbers are errors.
Expected<primitives::Point> point_from_json(const nlohmann::json& point, const std::vector<std::string>& dims,
                                            const std::string& pointer);
// A full state as a point object over every dimension.
nlohmann::json point_to_json(const Eigen::VectorXd& full_state, const std::vector<std::string>& dims);
// {"phase": [...], "mean": {"x": [...]}, "std": {"x": [...]}}
nlohmann::json trajectory_to_json(const primitives::Trajectory& trajectory,
                                  const std::vector<std::string>& dims);

// Reading helpers shared with the handlers: each appends located problems and returns false on failure.
bool read_number(const nlohmann::json& json, const std::string& pointer, double& out,
                 std::vector<Problem>& problems);
bool read_vector(const nlohmann::json& json, const std::string& pointer, Eigen::Index size,
                 Eigen::VectorXd& out, std::vector<Problem>& problems);
bool read_matrix(const nlohmann::json& json, const std::string& pointer, Eigen::Index rows, Eigen::Index cols,
                 Eigen::MatrixXd& out, std::vector<Problem>& problems);

}  // namespace mpseq::api
