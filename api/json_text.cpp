#include "api/json_text.hpp"

#include <vector>

namespace mpseq::api {

using nlohmann::json;

std::string json_text(const json& j) {
  std::string out;
  // nlohmann's serializer writes scalars (numbers, escaped strings) without recursion; containers
  // are walked here with an explicit stack.
  nlohmann::detail::serializer<json> scalars(nlohmann::detail::output_adapter<char>(out), ' ',
                                             json::error_handler_t::replace);
  json key = std::string();  // reused: object keys are escaped as JSON strings
  struct Frame {
    const json* container;
    json::const_iterator next;
  };
  std::vector<Frame> stack;
  auto open = [&](const json& v) {
    if (v.is_object() || v.is_array()) {
      if (v.empty()) {
        out += v.is_object() ? "{}" : "[]";
        return;
      }
      out += v.is_object() ? '{' : '[';
      stack.push_back(Frame{&v, v.cbegin()});
      return;
    }
    scalars.dump(v, false, false, 0);
  };
  open(j);
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.next == top.container->cend()) {
      out += top.container->is_object() ? '}' : ']';
      stack.pop_back();
      continue;
    }
    if (top.next != top.container->cbegin()) out += ',';
    const json::const_iterator item = top.next++;
    if (top.container->is_object()) {
      key.get_ref<std::string&>() = item.key();
      scalars.dump(key, false, false, 0);
      out += ':';
    }
    open(*item);  // may push, which can move `top`: it is not used after this
  }
  return out;
}

}  // namespace mpseq::api
