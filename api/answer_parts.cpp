#include "api/answer_parts.hpp"

#include <vector>

#include "api/json_body.hpp"

namespace mpseq::api {

namespace {

std::string known_list() {
  std::string list;
  for (const auto name : kAnswerPartNames) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

}  // namespace

AnswerParts AnswerParts::defaults() {
  AnswerParts parts = none();
  for (const auto part : {AnswerPart::terminals, AnswerPart::steps, AnswerPart::trajectory, AnswerPart::tree})
    parts.add(part);
  return parts;
}

Expected<AnswerParts> answer_parts_from_json(const nlohmann::json& include, const std::string& pointer) {
  if (!include.is_array())
    return Error::at(pointer, "must be an array of answer parts (" + known_list() + ")");
  AnswerParts parts = AnswerParts::none();
  std::vector<Problem> problems;
  for (std::size_t i = 0; i < include.size() && problems.size() < std::size(kAnswerPartNames); ++i) {
    const std::string where = pointer_append(pointer, i);
    const nlohmann::json& item = include[i];
    std::size_t found = std::size(kAnswerPartNames);
    if (item.is_string())
      for (std::size_t k = 0; k < std::size(kAnswerPartNames); ++k)
        if (item.get_ref<const std::string&>() == kAnswerPartNames[k]) found = k;
    if (found == std::size(kAnswerPartNames)) {
      problems.push_back({where, "unknown answer part (known: " + known_list() + ")"});
      continue;
    }
    const auto part = static_cast<AnswerPart>(1u << found);
    if (parts.has(part)) {
      problems.push_back({where, "\"" + std::string(kAnswerPartNames[found]) + "\" is listed twice"});
      continue;
    }
    parts.add(part);
  }
  if (!problems.empty()) return Error::invalid("the answer parts are invalid", std::move(problems));
  return parts;
}

}  // namespace mpseq::api
