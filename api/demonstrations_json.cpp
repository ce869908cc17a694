#include "api/demonstrations_json.hpp"

#include <nlohmann/json.hpp>

namespace mpseq::api {

using nlohmann::json;

std::string demonstrations_text(const std::vector<primitives::MovementRecording>& demonstrations,
                                const std::vector<std::string>& dims, int basis_functions) {
  json list = json::array();
  for (const auto& d : demonstrations) {
    json points = json::array();
    for (Eigen::Index i = 0; i < d.points.rows(); ++i) {
      std::vector<double> sample(static_cast<std::size_t>(d.points.cols()));
      for (Eigen::Index k = 0; k < d.points.cols(); ++k) sample[static_cast<std::size_t>(k)] = d.points(i, k);
      points.push_back(json(std::move(sample)));
    }
    list.push_back({{"time", std::vector<double>(d.time.data(), d.time.data() + d.time.size())},
                    {"points", std::move(points)}});
  }
  const json document = {
      {"dims", dims}, {"basis", {{"n", basis_functions}}}, {"demonstrations", std::move(list)}};
  return document.dump();
}

}  // namespace mpseq::api
