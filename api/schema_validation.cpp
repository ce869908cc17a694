// valijson reports errors by exception only when asked; otherwise it aborts.
#define VALIJSON_USE_EXCEPTIONS 1
#include "api/schema_validation.hpp"

#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "api/schema_registry.hpp"

namespace mpseq::api {
namespace {

// valijson's remote-document hooks are plain function pointers: they serve the embedded files.
const nlohmann::json* fetch_embedded(const std::string& uri) {
  std::string file = uri;
  if (const auto slash = file.find_last_of('/'); slash != std::string::npos) file = file.substr(slash + 1);
  const auto text = embedded_schema(file);
  if (!text) return nullptr;
  return new nlohmann::json(nlohmann::json::parse(*text));
}

void free_embedded(const nlohmann::json* doc) { delete doc; }

struct CompiledSchemas {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const valijson::Schema>, std::less<>> by_file;
};

CompiledSchemas& compiled() {
  static CompiledSchemas instance;
  return instance;
}

// Parsed on first use and kept: a valijson::Schema is read-only during validation.
Expected<std::shared_ptr<const valijson::Schema>> schema_for(std::string_view file) {
  auto& cache = compiled();
  std::lock_guard lock(cache.mutex);
  if (auto it = cache.by_file.find(file); it != cache.by_file.end()) return it->second;
  const auto text = embedded_schema(file);
  if (!text) return Error{ErrorCode::internal, "no schema named " + std::string(file), {}};
  try {
    const auto document = nlohmann::json::parse(*text);
    auto schema = std::make_shared<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(document);
    parser.populateSchema(adapter, *schema, fetch_embedded, free_embedded);
    cache.by_file.emplace(std::string(file), schema);
    return std::shared_ptr<const valijson::Schema>(schema);
  } catch (const std::exception& e) {
    return Error{ErrorCode::internal, "schema " + std::string(file) + " is broken: " + e.what(), {}};
  }
}

// valijson names places as "<root>", "[rules]", "[3]"; a JSON pointer is "/rules/3".
std::string to_pointer(const std::vector<std::string>& context) {
  std::string pointer;
  for (const auto& part : context) {
    if (part == "<root>") continue;
    std::string token = part;
    if (token.size() >= 2 && token.front() == '[' && token.back() == ']') token = token.substr(1, token.size() - 2);
    if (token.size() >= 2 && token.front() == '"' && token.back() == '"') token = token.substr(1, token.size() - 2);
    std::string escaped;
    for (char c : token) {
      if (c == '~') escaped += "~0";
      else if (c == '/') escaped += "~1";
      else escaped += c;
    }
    pointer += "/" + escaped;
  }
  return pointer;
}

// ---- Locating the problems of a document the schema refuses, within bounds.
//
// valijson collecting errors (ValidationResults) checks every value and keeps every error, two or
// three for each wrong member, each with its path: 8 MiB of {"rules": [{}, {}, ...]} took 12 s and
// GBs to answer. So a document is first checked without collecting (valijson then stops at the
// first failure), and only a refused one is walked again, collecting, through CountingAdapter: the
// nlohmann adapter, with array and object iterators that count their steps and look at the errors
// found so far. The walk stops once kMaxProblems distinct problems are found: they are the first
// ones in valijson's order, so the answer is the one the whole walk would give. It also stops after
// kLocateSteps steps, as the errors of oneOf branches are kept apart until the branches are done;
// the problems found by then are still the first ones, maybe fewer, or none if the first lies
// further on (a refusal without a place).

constexpr std::size_t kMaxProblems = 100;
constexpr std::size_t kLocateSteps = 100000;

struct LocateBudget {
  const valijson::ValidationResults* results = nullptr;
  std::size_t steps_left = kLocateSteps;
  std::size_t examined = 0;        // errors of results already counted
  std::set<std::string> distinct;  // their pointer and description
};
thread_local LocateBudget* locate_budget = nullptr;
struct LocatedEnough {};  // not a std::exception: validate_against_schema tells it apart

std::string problem_key(const valijson::ValidationResults::Error& error) {
  return to_pointer(error.context) + "\n" + error.description;
}

void step() {
  LocateBudget* budget = locate_budget;
  if (!budget) return;
  if (budget->steps_left == 0) throw LocatedEnough{};
  --budget->steps_left;
  for (const std::size_t n = budget->results->numErrors(); budget->examined < n; ++budget->examined)
    budget->distinct.insert(
        problem_key(*std::next(budget->results->begin(), static_cast<std::ptrdiff_t>(budget->examined))));
  if (budget->distinct.size() >= kMaxProblems) throw LocatedEnough{};
}

class CountingAdapter;
using CountingMember = std::pair<std::string, CountingAdapter>;

class CountingArrayIterator {
 public:
  using iterator_category = std::bidirectional_iterator_tag;
  using value_type = CountingAdapter;
  using difference_type = std::ptrdiff_t;
  using pointer = CountingAdapter*;
  using reference = CountingAdapter&;

  explicit CountingArrayIterator(nlohmann::json::const_iterator it) : it_(it) {}
  CountingAdapter operator*() const;
  valijson::adapters::DerefProxy<CountingAdapter> operator->() const;
  bool operator==(const CountingArrayIterator& other) const { return it_ == other.it_; }
  bool operator!=(const CountingArrayIterator& other) const { return it_ != other.it_; }
  const CountingArrayIterator& operator++() {
    step();
    ++it_;
    return *this;
  }
  CountingArrayIterator operator++(int) {
    CountingArrayIterator before = *this;
    ++*this;
    return before;
  }
  const CountingArrayIterator& operator--() {
    --it_;
    return *this;
  }
  void advance(std::ptrdiff_t n) { it_ += n; }

 private:
  nlohmann::json::const_iterator it_;
};

class CountingObjectIterator {
 public:
  using iterator_category = std::bidirectional_iterator_tag;
  using value_type = CountingMember;
  using difference_type = std::ptrdiff_t;
  using pointer = CountingMember*;
  using reference = CountingMember&;

  explicit CountingObjectIterator(nlohmann::json::const_iterator it) : it_(it) {}
  CountingMember operator*() const;
  valijson::adapters::DerefProxy<CountingMember> operator->() const;
  bool operator==(const CountingObjectIterator& other) const { return it_ == other.it_; }
  bool operator!=(const CountingObjectIterator& other) const { return it_ != other.it_; }
  const CountingObjectIterator& operator++() {
    step();
    ++it_;
    return *this;
  }
  CountingObjectIterator operator++(int) {
    CountingObjectIterator before = *this;
    ++*this;
    return before;
  }
  const CountingObjectIterator& operator--() {
    --it_;
    return *this;
  }

 private:
  nlohmann::json::const_iterator it_;
};

const nlohmann::json& empty_array() {
  static const nlohmann::json array = nlohmann::json::array();
  return array;
}
const nlohmann::json& empty_object() {
  static const nlohmann::json object = nlohmann::json::object();
  return object;
}

class CountingArray {
 public:
  using const_iterator = CountingArrayIterator;
  using iterator = CountingArrayIterator;
  CountingArray() : value_(&empty_array()) {}
  explicit CountingArray(const nlohmann::json* value) : value_(value) {}
  CountingArrayIterator begin() const { return CountingArrayIterator(value_->cbegin()); }
  CountingArrayIterator end() const { return CountingArrayIterator(value_->cend()); }
  std::size_t size() const { return value_->size(); }

 private:
  const nlohmann::json* value_;
};

class CountingObject {
 public:
  using const_iterator = CountingObjectIterator;
  using iterator = CountingObjectIterator;
  CountingObject() : value_(&empty_object()) {}
  explicit CountingObject(const nlohmann::json* value) : value_(value) {}
  CountingObjectIterator begin() const { return CountingObjectIterator(value_->cbegin()); }
  CountingObjectIterator end() const { return CountingObjectIterator(value_->cend()); }
  CountingObjectIterator find(const std::string& name) const {
    return CountingObjectIterator(value_->find(name));
  }
  std::size_t size() const { return value_->size(); }

 private:
  const nlohmann::json* value_;
};

// nlohmann's value wrapper, with arrays and objects that count.
class CountingValue : public valijson::adapters::NlohmannJsonValue {
 public:
  CountingValue() : NlohmannJsonValue(empty_object()), value_(&empty_object()) {}
  explicit CountingValue(const nlohmann::json* value) : NlohmannJsonValue(*value), value_(value) {}
  opt::optional<CountingArray> getArrayOptional() const {
    if (value_->is_array()) return opt::make_optional(CountingArray(value_));
    return {};
  }
  opt::optional<CountingObject> getObjectOptional() const {
    if (value_->is_object()) return opt::make_optional(CountingObject(value_));
    return {};
  }

 private:
  const nlohmann::json* value_;
};

class CountingAdapter
    : public valijson::adapters::BasicAdapter<CountingAdapter, CountingArray, CountingMember, CountingObject,
                                              CountingValue> {
 public:
  CountingAdapter() = default;
  explicit CountingAdapter(const nlohmann::json* value) : BasicAdapter(CountingValue(value)) {}
};

CountingAdapter CountingArrayIterator::operator*() const {
  return CountingAdapter(&*it_);
}
valijson::adapters::DerefProxy<CountingAdapter> CountingArrayIterator::operator->() const {
  return valijson::adapters::DerefProxy<CountingAdapter>(**this);
}
CountingMember CountingObjectIterator::operator*() const {
  return CountingMember(it_.key(), CountingAdapter(&it_.value()));
}
valijson::adapters::DerefProxy<CountingMember> CountingObjectIterator::operator->() const {
  return valijson::adapters::DerefProxy<CountingMember>(**this);
}

// ---- Matrices of numbers, set aside while the rest is checked.
//
// A 2000 x 2000 covariance is 4 M numbers, and valijson copies its context path for every item it
// visits: 0.4 s of such a library's upload. The schemas give every covariance common.json's
// "matrix", which asks for nothing but an array of arrays of numbers, and nothing else in them
// looks into it; so a covariance of that shape is valid wherever it stands. It is moved out (an
// empty array, as valid, in its place) while valijson checks the rest without collecting, and put
// back before anything else reads the document. A covariance of another shape stays for valijson
// to refuse, and a refused body is located on the whole document, so every answer is the one the
// whole check gives. tests/api/schema_validation_test.cpp pins the schema text this relies on.
struct MatrixPlace {
  std::string_view schema_file;
  std::vector<std::string_view> path;  // members from the root; "*": each member of an object
};

const std::vector<MatrixPlace>& matrix_places() {
  static const std::vector<MatrixPlace> places = {
      {"library.json", {"primitives", "*", "cov"}},
      {"sequence_request.json", {"library", "primitives", "*", "cov"}},
  };
  return places;
}

bool is_number_matrix(const nlohmann::json& j) {
  if (!j.is_array()) return false;
  for (const auto& row : j) {
    if (!row.is_array()) return false;
    for (const auto& v : row)
      if (!v.is_number()) return false;
  }
  return true;
}

void find_matrices(nlohmann::json& at, const std::vector<std::string_view>& path, std::size_t depth,
                   std::vector<nlohmann::json*>& out) {
  if (depth == path.size()) {
    if (is_number_matrix(at)) out.push_back(&at);
    return;
  }
  if (!at.is_object()) return;
  if (path[depth] == "*") {
    for (auto& member : at.items()) find_matrices(member.value(), path, depth + 1, out);
    return;
  }
  if (const auto it = at.find(path[depth]); it != at.end()) find_matrices(*it, path, depth + 1, out);
}

class MatricesSetAside {
 public:
  MatricesSetAside(std::string_view schema_file, nlohmann::json& document) {
    std::vector<nlohmann::json*> found;
    for (const auto& place : matrix_places())
      if (place.schema_file == schema_file) find_matrices(document, place.path, 0, found);
    held_.reserve(found.size());
    for (nlohmann::json* matrix : found) {
      held_.emplace_back(matrix, std::move(*matrix));
      *matrix = nlohmann::json::array();
    }
  }
  ~MatricesSetAside() {
    for (auto& [place, matrix] : held_) *place = std::move(matrix);
  }
  MatricesSetAside(const MatricesSetAside&) = delete;
  MatricesSetAside& operator=(const MatricesSetAside&) = delete;

 private:
  std::vector<std::pair<nlohmann::json*, nlohmann::json>> held_;
};

// The check without collecting: valijson stops at the first failure.
Expected<bool> passes(const valijson::Schema& schema, const nlohmann::json& document) {
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  try {
    valijson::adapters::NlohmannJsonAdapter adapter(document);
    return validator.validate(schema, adapter, nullptr);
  } catch (const std::exception&) {
    return Error{ErrorCode::internal, "schema validation failed unexpectedly", {}};
  }
}

// The problems of a refused document, within bounds.
Error located_problems(const valijson::Schema& schema, std::string_view schema_file,
                       const nlohmann::json& document);

}  // namespace

Expected<void> validate_against_schema(std::string_view schema_file, nlohmann::json& document) {
  auto schema = schema_for(schema_file);
  if (!schema) return schema.take_error();
  Expected<bool> valid = false;
  {
    MatricesSetAside aside(schema_file, document);
    valid = passes(**schema, document);
  }
  if (!valid) return valid.take_error();
  if (*valid) return {};
  return located_problems(**schema, schema_file, document);
}

Expected<void> validate_against_schema(std::string_view schema_file, const nlohmann::json& document) {
  auto schema = schema_for(schema_file);
  if (!schema) return schema.take_error();
  auto valid = passes(**schema, document);
  if (!valid) return valid.take_error();
  if (*valid) return {};
  return located_problems(**schema, schema_file, document);
}

namespace {

Error located_problems(const valijson::Schema& schema, std::string_view schema_file,
                       const nlohmann::json& document) {
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  // Refused: where? (In bounded time: CountingAdapter.) valijson reports a failing oneOf/allOf
  // parent after its children; keep the most specific message per place, and at most a bounded
  // number, so a huge wrong body gives a readable answer.
  valijson::ValidationResults results;
  try {
    LocateBudget budget;
    budget.results = &results;
    struct Counting {
      explicit Counting(LocateBudget& b) { locate_budget = &b; }
      ~Counting() { locate_budget = nullptr; }
    } counting(budget);
    validator.validate(schema, CountingAdapter(&document), &results);
  } catch (const LocatedEnough&) {
    // the first problems are found (or the steps are spent): they are the answer
  } catch (const std::exception&) {
    return Error{ErrorCode::internal, "schema validation failed unexpectedly", {}};
  }
  std::vector<Problem> problems;
  std::set<std::string> seen;
  valijson::ValidationResults::Error error;
  while (results.popError(error) && problems.size() < kMaxProblems) {
    if (!seen.insert(problem_key(error)).second) continue;
    problems.push_back(Problem{to_pointer(error.context), error.description});
  }
  if (problems.empty())
    problems.push_back(Problem{"", "the problem was not located within the first " +
                                       std::to_string(kLocateSteps) + " values checked"});
  std::string summary = "the body does not match the schema " + std::string(schema_file);
  summary +=
      ": " + (problems.front().where.empty() ? "" : problems.front().where + ": ") + problems.front().message;
  return Error{ErrorCode::invalid_input, std::move(summary), std::move(problems)};
}

}  // namespace

Expected<void> check_embedded_schemas() {
  for (const auto& s : embedded_schemas()) {
    if (s.file == "openapi.json") continue;  // OpenAPI, not a JSON Schema
    auto schema = schema_for(s.file);
    if (!schema) return schema.take_error();
  }
  return {};
}

}  // namespace mpseq::api
