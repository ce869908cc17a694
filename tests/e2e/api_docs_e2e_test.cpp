// End-to-end: docs/api.md is what the server does. Every example of docs/api.md (an ```http request
// block and the ```http response block after it) is sent, in the document's order, to the real
// `mpseq serve` on loopback, and the live answer must be the documented one (status, the headers
// shown, the body by the rules of docs/api.md § How the examples are checked). Every request body
// must fit its schema in schemas/ (or break it, when marked `invalid`), every JSON answer the
// schema /openapi.json gives for its status, and every route of /openapi.json must have a section
// with an example in docs/api.md, and every section a route.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/schema_validation.hpp"
#include "server_process.hpp"

namespace mpseq::e2e {
namespace {

using nlohmann::json;
using Vars = std::map<std::string, std::string>;

const std::string kEllipsis = "\xE2\x80\xA6";  // "…": any value, or any text inside a string

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A route as docs/api.md and /openapi.json name it: "POST /v1/sequences".
struct Route {
  std::string method, path;
  std::string name() const { return method + " " + path; }
  bool operator<(const Route& o) const { return name() < o.name(); }
  bool operator==(const Route& o) const { return name() == o.name(); }
};

struct Message {
  std::string first_line;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
};

// "first line \n Header: value \n … \n\n body": the head ends at the first empty line.
Message split_message(const std::string& text) {
  Message m;
  std::istringstream in(text);
  std::string line;
  std::getline(in, m.first_line);
  while (std::getline(in, line) && !trim(line).empty()) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    m.headers.emplace_back(trim(line.substr(0, colon)), trim(line.substr(colon + 1)));
  }
  std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!rest.empty() && rest.back() == '\n') rest.pop_back();
  m.body = rest;
  return m;
}

struct Example {
  int line = 0;                  // of the ```http request fence in docs/api.md
  std::optional<Route> section;  // the ### METHOD /path section it is in, if any
  std::set<std::string> flags;   // poll, invalid
  Message request, response;
  std::string method, target;  // from the request line; target may hold {{name}}
  int status = 0;
};

struct Document {
  std::vector<Route> sections;
  std::vector<Example> examples;
  std::vector<std::string> problems;  // malformed blocks
};

Document parse_document(const std::string& markdown) {
  Document doc;
  static const std::regex section_heading(R"(^###\s+(GET|POST|DELETE|PUT|PATCH)\s+(\S+)\s*$)");
  static const std::regex other_heading(R"(^#{1,3}\s.*)");
  std::istringstream in(markdown);
  std::string line;
  int number = 0;
  std::optional<Route> section;
  std::optional<Example> pending;  // a request waiting for its response
  while (std::getline(in, line)) {
    ++number;
    std::smatch m;
    if (std::regex_match(line, m, section_heading)) {
      section = Route{m[1], m[2]};
      doc.sections.push_back(*section);
      continue;
    }
    if (std::regex_match(line, other_heading)) {
      section.reset();
      continue;
    }
    if (line.rfind("```http request", 0) != 0 && line.rfind("```http response", 0) != 0) continue;
    const bool is_request = line.rfind("```http request", 0) == 0;
    std::istringstream words(line.substr(line.find(' ') + 1));
    std::string kind, flag;
    words >> kind;
    std::set<std::string> flags;
    while (words >> flag) flags.insert(flag);
    const int fence = number;
    std::string text;
    bool closed = false;
    while (std::getline(in, line)) {
      ++number;
      if (line.rfind("```", 0) == 0) {
        closed = true;
        break;
      }
      text += line + "\n";
    }
    if (!closed) doc.problems.push_back("line " + std::to_string(fence) + ": the block is not closed");
    if (is_request) {
      if (pending)
        doc.problems.push_back("line " + std::to_string(pending->line) + ": a request without its response");
      Example e;
      e.line = fence;
      e.section = section;
      e.flags = flags;
      e.request = split_message(text);
      std::istringstream first(e.request.first_line);
      first >> e.method >> e.target;
      if (e.method.empty() || e.target.empty() || e.target[0] != '/')
        doc.problems.push_back("line " + std::to_string(fence) + ": a request starts with \"METHOD /path\"");
      pending = std::move(e);
    } else {
      if (!pending) {
        doc.problems.push_back("line " + std::to_string(fence) + ": a response without a request before it");
        continue;
      }
      pending->response = split_message(text);
      std::istringstream first(pending->response.first_line);
      std::string version;
      first >> version >> pending->status;
      if (version.rfind("HTTP/", 0) != 0 || pending->status < 100)
        doc.problems.push_back("line " + std::to_string(fence) +
                               ": a response starts with \"HTTP/1.1 <status>\"");
      doc.examples.push_back(std::move(*pending));
      pending.reset();
    }
  }
  if (pending)
    doc.problems.push_back("line " + std::to_string(pending->line) + ": a request without its response");
  return doc;
}

// `{{name}}` replaced by its value; the names used before any answer set them are reported.
std::string substitute(const std::string& text, const Vars& vars,
                       std::vector<std::string>* unknown = nullptr) {
  static const std::regex var(R"(\{\{([a-z_0-9]+)\}\})");
  std::string out;
  auto begin = std::sregex_iterator(text.begin(), text.end(), var);
  std::size_t at = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    out += text.substr(at, static_cast<std::size_t>(it->position()) - at);
    const auto found = vars.find((*it)[1]);
    if (found != vars.end()) {
      out += found->second;
    } else {
      out += it->str();
      if (unknown) unknown->push_back(it->str());
    }
    at = static_cast<std::size_t>(it->position() + it->length());
  }
  return out + text.substr(at);
}

// A documented string against a live one: `…` is any text, `{{name}}` a known value or, for a
// new name, any text that is then captured into `caps`.
bool match_text(const std::string& pattern, const std::string& text, const Vars& vars, Vars& caps) {
  struct Token {
    enum Kind { literal, any, capture } kind;
    std::string value;
  };
  std::vector<Token> tokens;
  static const std::regex var(R"(\{\{([a-z_0-9]+)\}\})");
  std::size_t at = 0;
  auto literal = [&](const std::string& piece) {
    std::size_t from = 0;
    for (auto e = piece.find(kEllipsis); e != std::string::npos; e = piece.find(kEllipsis, from)) {
      if (e > from) tokens.push_back({Token::literal, piece.substr(from, e - from)});
      tokens.push_back({Token::any, ""});
      from = e + kEllipsis.size();
    }
    if (from < piece.size()) tokens.push_back({Token::literal, piece.substr(from)});
  };
  for (auto it = std::sregex_iterator(pattern.begin(), pattern.end(), var); it != std::sregex_iterator();
       ++it) {
    literal(pattern.substr(at, static_cast<std::size_t>(it->position()) - at));
    const std::string name = (*it)[1];
    if (auto known = vars.find(name); known != vars.end())
      tokens.push_back({Token::literal, known->second});
    else if (auto captured = caps.find(name); captured != caps.end())
      tokens.push_back({Token::literal, captured->second});
    else
      tokens.push_back({Token::capture, name});
    at = static_cast<std::size_t>(it->position() + it->length());
  }
  literal(pattern.substr(at));

  std::size_t pos = 0;
  const Token* open = nullptr;  // the wildcard or capture before the next literal
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const Token& t = tokens[i];
    if (t.kind != Token::literal) {
      open = &t;
      continue;
    }
    std::size_t start;
    if (!open) {
      if (text.compare(pos, t.value.size(), t.value) != 0) return false;
      start = pos;
    } else if (i + 1 == tokens.size()) {  // the last literal ends the text
      if (text.size() < t.value.size() + pos ||
          text.compare(text.size() - t.value.size(), t.value.size(), t.value) != 0)
        return false;
      start = text.size() - t.value.size();
    } else {
      start = text.find(t.value, pos);
      if (start == std::string::npos) return false;
    }
    if (open && open->kind == Token::capture) caps[open->value] = text.substr(pos, start - pos);
    open = nullptr;
    pos = start + t.value.size();
  }
  if (!open) return pos == text.size();
  if (open->kind == Token::capture) caps[open->value] = text.substr(pos);
  return true;
}

std::string brief(const json& j) {
  auto s = j.dump();
  return s.size() > 160 ? s.substr(0, 160) + "…" : s;
}

// A documented JSON value against the live one, by docs/api.md § How the examples are checked.
void match_json(const json& doc, const json& live, const std::string& where, const Vars& vars, Vars& caps,
                std::vector<std::string>& errors) {
  if (doc.is_string() && doc.get<std::string>() == kEllipsis) return;
  const std::string at = where.empty() ? "/" : where;
  if (doc.is_string()) {
    if (!live.is_string() || !match_text(doc.get<std::string>(), live.get<std::string>(), vars, caps))
      errors.push_back(at + ": documented " + doc.dump() + ", live " + brief(live));
    return;
  }
  if (doc.is_number()) {
    if (!live.is_number()) errors.push_back(at + ": documented a number, live " + brief(live));
    return;
  }
  if (doc.is_boolean() || doc.is_null()) {
    if (doc != live) errors.push_back(at + ": documented " + doc.dump() + ", live " + brief(live));
    return;
  }
  if (doc.is_array()) {
    if (!live.is_array()) {
      errors.push_back(at + ": documented an array, live " + brief(live));
      return;
    }
    const bool open = !doc.empty() && doc.back().is_string() && doc.back().get<std::string>() == kEllipsis;
    const std::size_t shown = open ? doc.size() - 1 : doc.size();
    if (open ? live.size() < shown : live.size() != shown) {
      errors.push_back(at + ": documented " + std::to_string(shown) + (open ? " or more" : "") +
                       " items, live " + std::to_string(live.size()));
      return;
    }
    for (std::size_t i = 0; i < shown; ++i)
      match_json(doc[i], live[i], where + "/" + std::to_string(i), vars, caps, errors);
    return;
  }
  if (!live.is_object()) {
    errors.push_back(at + ": documented an object, live " + brief(live));
    return;
  }
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (it.key() == kEllipsis) continue;
    if (!live.contains(it.key())) {
      errors.push_back(where + "/" + it.key() + ": documented, not in the live answer");
      continue;
    }
    match_json(it.value(), live[it.key()], where + "/" + it.key(), vars, caps, errors);
  }
  if (!doc.contains(kEllipsis))
    for (auto it = live.begin(); it != live.end(); ++it)
      if (!doc.contains(it.key()))
        errors.push_back(where + "/" + it.key() + ": in the live answer, not documented");
}

std::string media_type(const std::string& content_type) {
  return lower(trim(content_type.substr(0, content_type.find(';'))));
}

bool is_json_media(const std::string& media) {
  return media == "application/json" || media == "application/problem+json";
}

// /openapi.json: which operation a request is, and the schemas of its body and answers.
class Openapi {
 public:
  explicit Openapi(json doc) : doc_(std::move(doc)) {
    for (auto it = doc_["paths"].begin(); it != doc_["paths"].end(); ++it)
      for (auto op = it.value().begin(); op != it.value().end(); ++op) {
        std::string method = op.key();
        for (auto& c : method) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        if (method == "GET" || method == "POST" || method == "DELETE" || method == "PUT" || method == "PATCH")
          routes_.push_back(Route{method, it.key()});
      }
  }

  const std::vector<Route>& routes() const { return routes_; }

  // The route a concrete request is: the template that matches with the fewest parameters.
  std::optional<Route> route_of(const std::string& method, const std::string& target) const {
    const std::string path = target.substr(0, target.find('?'));
    std::optional<Route> best;
    std::size_t best_params = SIZE_MAX;
    for (const auto& r : routes_) {
      if (r.method != method) continue;
      std::string pattern;
      std::size_t params = 0;
      for (std::size_t i = 0; i < r.path.size(); ++i) {
        if (r.path[i] == '{') {
          pattern += "[^/]+";
          i = r.path.find('}', i);
          ++params;
        } else if (std::string("\\^$.|?*+()[]").find(r.path[i]) != std::string::npos) {
          pattern += std::string("\\") + r.path[i];
        } else {
          pattern += r.path[i];
        }
      }
      if (std::regex_match(path, std::regex(pattern)) && params < best_params) {
        best = r;
        best_params = params;
      }
    }
    return best;
  }

  const json& operation(const Route& r) const { return doc_["paths"][r.path][lower(r.method)]; }

  // "grammar.json" for {"$ref": "v1/schemas/grammar.json"}; empty when the schema is inline.
  static std::string schema_file(const json& media) {
    if (!media.contains("schema") || !media["schema"].contains("$ref")) return "";
    const std::string ref = media["schema"]["$ref"];
    const std::string prefix = "v1/schemas/";
    return ref.rfind(prefix, 0) == 0 ? ref.substr(prefix.size()) : "";
  }

  std::string request_schema(const Route& r, const std::string& media) const {
    const json& op = operation(r);
    if (!op.contains("requestBody") || !op["requestBody"]["content"].contains(media)) return "";
    return schema_file(op["requestBody"]["content"][media]);
  }

  bool has_request_body(const Route& r) const { return operation(r).contains("requestBody"); }

  // The answer documented for `status`, its $ref to components resolved; null when there is none.
  json response(const Route& r, int status) const {
    const json& responses = operation(r)["responses"];
    const auto key = std::to_string(status);
    if (!responses.contains(key)) return nullptr;
    json answer = responses[key];
    if (answer.contains("$ref")) {
      const std::string ref = answer["$ref"];
      answer = doc_.at(json::json_pointer(ref.substr(1)));
    }
    return answer;
  }

 private:
  json doc_;
  std::vector<Route> routes_;
};

std::string problems_text(const Error& e) {
  std::string out = e.message;
  for (const auto& p : e.problems)
    out += "\n    " + (p.where.empty() ? std::string("/") : p.where) + ": " + p.message;
  return out;
}

class ApiDocsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_dir_ = new std::string(make_temp_dir("mpseq-api-docs-e2e"));
    server_ =
        new ServerProcess(*data_dir_, {"--preload", source_dir() + "/examples/tictactoe", "--threads", "2"});
    ASSERT_TRUE(server_->wait_ready()) << server_->log();
    document_ = new Document(parse_document(read_text_file(source_dir() + "/docs/api.md")));
    httplib::Client c("127.0.0.1", server_->port());
    auto r = c.Get("/openapi.json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    openapi_ = new Openapi(json::parse(r->body));
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(), 0) << server_->log();
    delete server_;
    std::filesystem::remove_all(*data_dir_);
    delete data_dir_;
    delete document_;
    delete openapi_;
  }

  static ServerProcess* server_;
  static std::string* data_dir_;
  static Document* document_;
  static Openapi* openapi_;
};
ServerProcess* ApiDocsTest::server_ = nullptr;
std::string* ApiDocsTest::data_dir_ = nullptr;
Document* ApiDocsTest::document_ = nullptr;
Openapi* ApiDocsTest::openapi_ = nullptr;

TEST_F(ApiDocsTest, TheExamplesAreWellFormed) {
  for (const auto& p : document_->problems) ADD_FAILURE() << "docs/api.md " << p;
  EXPECT_GE(document_->examples.size(), openapi_->routes().size());
  for (const auto& e : document_->examples) {
    for (const auto& f : e.flags)
      EXPECT_TRUE(f == "poll" || f == "invalid") << "docs/api.md line " << e.line << ": unknown flag " << f;
    // In a route's section every request is one of /openapi.json (a job set up to be cancelled
    // may be another route's); only the errors section shows requests no route takes.
    if (!e.section) continue;
    EXPECT_TRUE(openapi_->route_of(e.method, e.target))
        << "docs/api.md line " << e.line << ": " << e.method << " " << e.target << " in the section of "
        << e.section->name() << " is no route of /openapi.json";
  }
}

TEST_F(ApiDocsTest, EveryRouteOfOpenapiHasASectionWithAnExampleAndEverySectionIsARoute) {
  const std::set<Route> documented(document_->sections.begin(), document_->sections.end());
  const std::set<Route> served(openapi_->routes().begin(), openapi_->routes().end());
  for (const auto& r : served)
    EXPECT_TRUE(documented.count(r)) << r.name() << " is in /openapi.json, not in docs/api.md";
  for (const auto& r : documented)
    EXPECT_TRUE(served.count(r)) << r.name() << " is in docs/api.md, not in /openapi.json";
  EXPECT_EQ(documented.size(), document_->sections.size()) << "a route has two sections in docs/api.md";
  std::set<Route> with_example;  // sections with an example of their own route
  for (const auto& e : document_->examples)
    if (const auto route = openapi_->route_of(e.method, e.target); e.section && route && *route == *e.section)
      with_example.insert(*e.section);
  for (const auto& r : documented)
    EXPECT_TRUE(with_example.count(r)) << r.name() << " has no example in docs/api.md";
}

TEST_F(ApiDocsTest, EveryRequestBodyFitsItsSchemaUnlessMarkedInvalid) {
  int checked = 0;
  for (const auto& e : document_->examples) {
    SCOPED_TRACE("docs/api.md line " + std::to_string(e.line) + ": " + e.method + " " + e.target);
    const auto route = openapi_->route_of(e.method, e.target);
    const bool invalid = e.flags.count("invalid") > 0;
    std::string content_type;
    for (const auto& [k, v] : e.request.headers)
      if (lower(k) == "content-type") content_type = v;
    const auto media = media_type(content_type);
    if (trim(e.request.body).empty() || !is_json_media(media) || !route) {
      EXPECT_FALSE(invalid) << "marked invalid, but there is no JSON body with a schema to break";
      continue;
    }
    const std::string schema = openapi_->request_schema(*route, media);
    ASSERT_FALSE(schema.empty()) << route->name() << " has no schema for " << media << " in /openapi.json";
    // Values of earlier answers stand in a body as strings, so a placeholder never changes its type.
    const auto body = json::parse(substitute(e.request.body, {}), nullptr, false);
    if (body.is_discarded()) {
      EXPECT_TRUE(invalid) << "the body is not JSON";
      continue;
    }
    const auto valid = api::validate_against_schema(schema, body);
    if (invalid)
      EXPECT_FALSE(valid) << "marked invalid, but the body fits " << schema;
    else
      EXPECT_TRUE(valid) << "the body does not fit " << schema << ": "
                         << (valid ? "" : problems_text(valid.error()));
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST_F(ApiDocsTest, EveryExampleGetsItsDocumentedAnswerFromALiveServer) {
  Vars vars;
  for (const auto& e : document_->examples) {
    SCOPED_TRACE("docs/api.md line " + std::to_string(e.line) + ": " + e.method + " " + e.target);
    std::vector<std::string> unknown;
    httplib::Request request;
    request.method = e.method;
    request.path = substitute(e.target, vars, &unknown);
    for (const auto& [k, v] : e.request.headers) request.headers.emplace(k, substitute(v, vars, &unknown));
    request.body = substitute(e.request.body, vars, &unknown);
    ASSERT_TRUE(unknown.empty()) << unknown.front() << " is used before an answer sets it";

    const auto route = openapi_->route_of(e.method, e.target);
    const bool poll = e.flags.count("poll") > 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(poll ? 30 : 0);
    std::vector<std::string> errors;
    Vars caps;
    int live_status = 0;
    std::string live_body, live_media;
    for (;;) {
      errors.clear();
      caps.clear();
      httplib::Client client("127.0.0.1", server_->port());
      client.set_read_timeout(60, 0);
      auto r = client.send(request);
      ASSERT_TRUE(r) << "no answer: " << httplib::to_string(r.error());
      live_status = r->status;
      live_body = r->body;
      live_media = media_type(r->get_header_value("Content-Type"));
      if (r->status != e.status)
        errors.push_back("status: documented " + std::to_string(e.status) + ", live " +
                         std::to_string(r->status));
      for (const auto& [name, value] : e.response.headers) {
        if (!r->has_header(name)) {
          errors.push_back("header " + name + ": documented, not in the live answer");
          continue;
        }
        const auto live = r->get_header_value(name);
        if (!match_text(value, live, vars, caps))
          errors.push_back("header " + name + ": documented \"" + value + "\", live \"" + live + "\"");
      }
      const auto documented = trim(e.response.body);
      if (!documented.empty() && (documented[0] == '{' || documented[0] == '[')) {
        const auto doc = json::parse(documented, nullptr, false);
        const auto live = json::parse(r->body, nullptr, false);
        if (doc.is_discarded())
          errors.push_back("the documented answer is not JSON");
        else if (live.is_discarded())
          errors.push_back("the live answer is not JSON: " + r->body.substr(0, 300));
        else
          match_json(doc, live, "", vars, caps, errors);
      } else {
        std::string text = r->body;
        for (auto at = text.find("\r\n"); at != std::string::npos; at = text.find("\r\n", at))
          text.erase(at, 1);
        while (!text.empty() && text.back() == '\n') text.pop_back();
        std::string pattern = e.response.body;
        while (!pattern.empty() && pattern.back() == '\n') pattern.pop_back();
        if (!match_text(pattern, text, vars, caps))
          errors.push_back("the text answer differs: live \"" + text.substr(0, 300) + "\"");
      }
      if (errors.empty() || std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::string all;
    for (const auto& err : errors) all += "\n  " + err;
    EXPECT_TRUE(errors.empty()) << "the live answer is not the documented one:" << all
                                << "\nlive body: " << live_body.substr(0, 2000);
    for (auto& [k, v] : caps) vars[k] = v;

    // The answer is one /openapi.json documents for this route, and fits its schema.
    const json live = is_json_media(live_media) ? json::parse(live_body, nullptr, false) : json();
    std::string schema;
    if (route) {
      const json answer = openapi_->response(*route, live_status);
      if (answer.is_null()) {
        ADD_FAILURE() << "/openapi.json lists no " << live_status << " answer for " << route->name();
      } else if (answer.contains("content") && answer["content"].contains(live_media)) {
        schema = Openapi::schema_file(answer["content"][live_media]);
      }
    }
    if (schema.empty() && live_media == "application/problem+json") schema = "problem.json";
    if (!schema.empty() && !live.is_discarded() && !live.is_null()) {
      const auto valid = api::validate_against_schema(schema, live);
      EXPECT_TRUE(valid) << "the live answer does not fit " << schema << ": "
                         << (valid ? "" : problems_text(valid.error()));
    }
  }
}

}  // namespace
}  // namespace mpseq::e2e
