#include "api/json_body.hpp"

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace mpseq::api {
namespace {

using nlohmann::json;

// Builds the document from nlohmann's SAX events with a stack of open containers, as its own DOM
// parser does, and refuses a container nested deeper than limits::kMaxJsonDepth. The callback parser
// (json::parse with a parser callback) did the same check but scanned the parent container after
// every member it closed, which is quadratic in the members of one object or array (3.11.2).
class DepthLimitedBuilder {
 public:
  explicit DepthLimitedBuilder(json& root) : root_(root) {}

  bool null() { return add(nullptr); }
  bool boolean(bool v) { return add(v); }
  bool number_integer(json::number_integer_t v) { return add(v); }
  bool number_unsigned(json::number_unsigned_t v) { return add(v); }
  bool number_float(json::number_float_t v, const json::string_t&) { return add(v); }
  bool string(json::string_t& v) { return add(std::move(v)); }
  bool binary(json::binary_t& v) { return add(json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(json::value_t::object); }
  bool key(json::string_t& k) {
    member_ = &stack_.back()->get_ref<json::object_t&>()[std::move(k)];  // a repeated key: the last wins
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(json::value_t::array); }
  bool end_array() { return close(); }

  // Exception is json::parse_error (a syntax error, with its byte offset) or json::out_of_range
  // (a number too large for a double).
  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& e) {
    if constexpr (std::is_same_v<Exception, json::parse_error>) {
      error_ = "malformed JSON at byte " + std::to_string(e.byte) + ": " +
               (e.id == 101 ? "syntax error" : "parse error");
    } else {
      error_ = std::string("malformed JSON: ") + e.what();
    }
    return false;
  }

  bool too_deep() const { return too_deep_; }
  const std::string& error() const { return error_; }

 private:
  // The new value's place: the root, the end of the open array, or the open object's last key.
  template <class Value>
  json* place(Value&& v) {
    if (stack_.empty()) {
      root_ = json(std::forward<Value>(v));
      return &root_;
    }
    json& parent = *stack_.back();
    if (parent.is_array()) {
      auto& items = parent.get_ref<json::array_t&>();
      items.emplace_back(std::forward<Value>(v));
      return &items.back();
    }
    *member_ = json(std::forward<Value>(v));
    return member_;
  }
  template <class Value>
  bool add(Value&& v) {
    place(std::forward<Value>(v));
    return true;
  }
  // The callback parser counted the containers already open: the outermost is at depth 0, and one
  // opened with limits::kMaxJsonDepth around it is refused. Stopping there leaves the rest unread.
  bool open(json::value_t type) {
    if (stack_.size() >= static_cast<std::size_t>(limits::kMaxJsonDepth)) {
      too_deep_ = true;
      return false;
    }
    stack_.push_back(place(type));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  json& root_;
  std::vector<json*> stack_;  // open containers, innermost last; each lives in the one before
  json* member_ = nullptr;
  bool too_deep_ = false;
  std::string error_;
};

}  // namespace

Expected<nlohmann::json> parse_json_depth_limited(std::string_view text) {
  json result;
  DepthLimitedBuilder builder(result);
  if (json::sax_parse(text.begin(), text.end(), &builder)) return result;
  if (builder.too_deep())
    return Error{ErrorCode::limit_exceeded,
                 "JSON nested deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels",
                 {Problem{"", "nesting too deep"}}};
  Error error = Error::at("", builder.error());
  error.code = ErrorCode::malformed;
  return error;
}

Expected<nlohmann::json> parse_json_body(std::string_view body) {
  if (body.size() > limits::kMaxBodyBytes)
    return Error{ErrorCode::limit_exceeded,
                 "body of " + std::to_string(body.size()) + " bytes exceeds the limit of " +
                     std::to_string(limits::kMaxBodyBytes) + " bytes",
                 {Problem{"", "body too large"}}};
  return parse_json_depth_limited(body);
}

static std::string escape_token(std::string_view token) {
  std::string out;
  for (char c : token) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string pointer_append(std::string_view base, std::string_view token) {
  return std::string(base) + "/" + escape_token(token);
}

std::string pointer_append(std::string_view base, std::size_t index) {
  return std::string(base) + "/" + std::to_string(index);
}

}  // namespace mpseq::api
