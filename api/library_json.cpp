#include "api/library_json.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "api/json_body.hpp"
#include "api/json_writer.hpp"
#include "api/resource_handlers.hpp"
#include "engine/primitives/basis.hpp"
#include "engine/primitives/covariance.hpp"
#include "engine/primitives/dmp.hpp"
#include "engine/primitives/preparation.hpp"
#include "engine/primitives/promp.hpp"

namespace mpseq::api {

namespace {

using nlohmann::json;
constexpr std::size_t kMaxProblemsPerField = 20;  // a bad 2000 x 2000 matrix should not yield 4M messages

void add(std::vector<Problem>& problems, std::string where, std::string message) {
  problems.push_back(Problem{std::move(where), std::move(message)});
}

Error invalid_with(const std::string& what, std::vector<Problem> problems) {
  std::string summary = what;
  if (!problems.empty()) {
    const auto& first = problems.front();
    summary += ": " + (first.where.empty() ? "" : first.where + ": ") + first.message;
    if (problems.size() > 1) summary += " (and " + std::to_string(problems.size() - 1) + " more)";
  }
  return Error{ErrorCode::invalid_input, std::move(summary), std::move(problems)};
}

bool read_count(const json& j, const std::string& pointer, int lo, int hi, int& out,
                std::vector<Problem>& problems) {
  double v = 0;
  if (!read_number(j, pointer, v, problems)) return false;
  if (v != std::floor(v)) {
    add(problems, pointer, "must be an integer");
    return false;
  }
  if (v < lo || v > hi) {
    add(problems, pointer, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
    return false;
  }
  out = static_cast<int>(v);
  return true;
}

// The basis object {"n": .., "overlap": ..} of a primitive over `dims` dimensions; overlap defaults
// to kDefaultOverlap. The reader takes the numbers; primitives::basis_problems says which basis is allowed.
bool read_basis(const json& j, const std::string& pointer, int dims, primitives::GaussianBasis& basis,
                std::vector<Problem>& problems) {
  if (!j.is_object()) {
    add(problems, pointer, "must be an object {\"n\": .., \"overlap\": ..}");
    return false;
  }
  bool ok = true;
  if (!j.contains("n")) {
    add(problems, pointer_append(pointer, "n"), "is required");
    ok = false;
  } else {
    ok = read_count(j["n"], pointer_append(pointer, "n"), std::numeric_limits<int>::min(),
                    std::numeric_limits<int>::max(), basis.n, problems) &&
         ok;
  }
  basis.overlap = primitives::kDefaultOverlap;
  if (j.contains("overlap"))
    ok = read_number(j["overlap"], pointer_append(pointer, "overlap"), basis.overlap, problems) && ok;
  if (!ok) return false;
  const auto found = primitives::basis_problems(basis, dims);
  for (const auto& p : found) add(problems, pointer + p.where, p.message);
  return found.empty();
}

// noise: a number for every dimension or one per dimension; finite and >= 0. Missing means 0.
bool read_noise(const json& j, const std::string& pointer, int dims, Eigen::VectorXd& out,
                std::vector<Problem>& problems) {
  out = Eigen::VectorXd::Zero(dims);
  if (j.is_number()) {
    double v = 0;
    if (!read_number(j, pointer, v, problems)) return false;
    if (v < 0.0) {
      add(problems, pointer, "must be >= 0 (a variance)");
      return false;
    }
    out.setConstant(v);
    return true;
  }
  if (!j.is_array()) {
    add(problems, pointer, "must be a number or an array with one number per dimension");
    return false;
  }
  if (!read_vector(j, pointer, dims, out, problems)) return false;
  bool ok = true;
  for (Eigen::Index i = 0; i < dims; ++i)
    if (out[i] < 0.0) {
      add(problems, pointer_append(pointer, static_cast<std::size_t>(i)), "must be >= 0 (a variance)");
      ok = false;
    }
  return ok;
}

// Symmetry, with the entry that breaks it.
bool check_symmetric(const Eigen::MatrixXd& cov, const std::string& pointer, std::vector<Problem>& problems) {
  if (cov.size() == 0) return true;
  const double scale = std::max(cov.cwiseAbs().maxCoeff(), 1e-300);
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < i; ++j)
      if (std::abs(cov(i, j) - cov(j, i)) > primitives::kSymmetryTolerance * scale) {
        add(problems,
            pointer_append(pointer_append(pointer, static_cast<std::size_t>(i)), static_cast<std::size_t>(j)),
            "covariance is not symmetric: differs from [" + std::to_string(j) + "][" + std::to_string(i) +
                "]");
        return false;
      }
  return true;
}

// The rest of the engine's check (PSD by factorisation), as a problem at the covariance.
bool check_psd(const Eigen::MatrixXd& cov, const std::string& pointer, std::vector<Problem>& problems) {
  if (cov.size() == 0) return true;
  if (auto problem = primitives::covariance_problem(cov)) {
    add(problems, pointer, "covariance " + *problem);
    return false;
  }
  return true;
}

// Symmetry with the entry that breaks it, then PSD by factorisation (engine check).
bool check_covariance(const Eigen::MatrixXd& cov, const std::string& pointer,
                      std::vector<Problem>& problems) {
  return check_symmetric(cov, pointer, problems) && check_psd(cov, pointer, problems);
}

json vector_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

json noise_json(const Eigen::VectorXd& noise) {
  if (noise.size() > 0 && (noise.array() == noise[0]).all()) return noise[0];
  return vector_json(noise);
}

Expected<primitives::PrimitivePtr> promp_from_json(const json& j, int dims, const std::string& pointer) {
  std::vector<Problem> problems;
  primitives::GaussianBasis basis;
  if (!j.contains("basis")) {
    add(problems, pointer_append(pointer, "basis"), "is required");
    return invalid_with("invalid ProMP", std::move(problems));
  }
  if (!read_basis(j["basis"], pointer_append(pointer, "basis"), dims, basis, problems))
    return invalid_with("invalid ProMP", std::move(problems));
  const long long weights = static_cast<long long>(basis.n) * dims;
  const auto size = static_cast<Eigen::Index>(weights);
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
  Eigen::VectorXd noise;
  bool ok = true;
  if (!j.contains("mean")) {
    add(problems, pointer_append(pointer, "mean"), "is required");
    ok = false;
  } else {
    ok = read_vector(j["mean"], pointer_append(pointer, "mean"), size, mean, problems) && ok;
  }
  // The covariance's factorisation (O(n^3): 0.35 s at 2000 x 2000) is ProMP::create's own check;
  // done here too only when another problem keeps create from running.
  bool symmetric = false;
  std::size_t psd_at = 0;  // where its problem goes among the others
  if (!j.contains("cov")) {
    add(problems, pointer_append(pointer, "cov"), "is required");
    ok = false;
  } else if (read_matrix(j["cov"], pointer_append(pointer, "cov"), size, size, cov, problems)) {
    symmetric = check_symmetric(cov, pointer_append(pointer, "cov"), problems);
    psd_at = problems.size();
    ok = symmetric && ok;
  } else {
    ok = false;
  }
  if (j.contains("noise"))
    ok = read_noise(j["noise"], pointer_append(pointer, "noise"), dims, noise, problems) && ok;
  else
    noise = Eigen::VectorXd::Zero(dims);
  if (!ok) {
    std::vector<Problem> psd;
    if (symmetric) check_psd(cov, pointer_append(pointer, "cov"), psd);
    problems.insert(problems.begin() + static_cast<std::ptrdiff_t>(psd_at), psd.begin(), psd.end());
    return invalid_with("invalid ProMP", std::move(problems));
  }
  auto promp = primitives::ProMP::create(basis, dims, std::move(mean), std::move(cov), std::move(noise));
  if (!promp) {
    Error e = promp.take_error();
    for (auto& p : e.problems) {
      if (p.where == "/cov") p.message = "covariance " + p.message;  // as check_psd says it
      p.where = pointer + p.where;
    }
    return invalid_with("invalid ProMP", std::move(e.problems));
  }
  return primitives::PrimitivePtr(std::move(promp).value());
}

// A Gaussian region {"mean": [d], "cov": [[d x d]]} of a DMP's start or goal.
bool read_region(const json& j, const std::string& pointer, int dims, primitives::Gaussian& out,
                 std::vector<Problem>& problems) {
  if (!j.is_object()) {
    add(problems, pointer, "must be an object {\"mean\": [..], \"cov\": [[..]]}");
    return false;
  }
  bool ok = true;
  for (const char* key : {"mean", "cov"})
    if (!j.contains(key)) {
      add(problems, pointer_append(pointer, key), "is required");
      ok = false;
    }
  if (!ok) return false;
  ok = read_vector(j["mean"], pointer_append(pointer, "mean"), dims, out.mean, problems);
  if (read_matrix(j["cov"], pointer_append(pointer, "cov"), dims, dims, out.cov, problems))
    ok = check_covariance(out.cov, pointer_append(pointer, "cov"), problems) && ok;
  else
    ok = false;
  return ok;
}

Expected<primitives::PrimitivePtr> dmp_from_json(const json& j, int dims, const std::string& pointer) {
  std::vector<Problem> problems;
  primitives::GaussianBasis basis;
  if (!j.contains("basis")) {
    add(problems, pointer_append(pointer, "basis"), "is required");
    return invalid_with("invalid DMP", std::move(problems));
  }
  if (!read_basis(j["basis"], pointer_append(pointer, "basis"), dims, basis, problems))
    return invalid_with("invalid DMP", std::move(problems));
  const long long size = static_cast<long long>(basis.n) * dims;
  bool ok = true;
  primitives::DmpGains gains;
  if (j.contains("gains")) {
    const auto& g = j["gains"];
    const std::string gp = pointer_append(pointer, "gains");
    if (!g.is_object()) {
      add(problems, gp, "must be an object {\"stiffness\", \"damping\", \"alpha_phase\"}");
      ok = false;
    } else {
      for (auto [key, target] : {std::pair<const char*, double*>{"stiffness", &gains.stiffness},
                                 std::pair<const char*, double*>{"damping", &gains.damping},
                                 std::pair<const char*, double*>{"alpha_phase", &gains.alpha_phase}}) {
        if (!g.contains(key)) continue;
        double v = 0;
        if (!read_number(g[key], pointer_append(gp, key), v, problems))
          ok = false;
        else if (v <= 0.0) {
          add(problems, pointer_append(gp, key), "must be > 0");
          ok = false;
        } else {
          *target = v;
        }
      }
    }
  }
  Eigen::VectorXd weights, noise;
  primitives::Gaussian start, goal;
  if (!j.contains("weights")) {
    add(problems, pointer_append(pointer, "weights"), "is required");
    ok = false;
  } else {
    ok = read_vector(j["weights"], pointer_append(pointer, "weights"), static_cast<Eigen::Index>(size),
                     weights, problems) &&
         ok;
  }
  for (auto [key, region] : {std::pair<const char*, primitives::Gaussian*>{"start", &start},
                             std::pair<const char*, primitives::Gaussian*>{"goal", &goal}}) {
    if (!j.contains(key)) {
      add(problems, pointer_append(pointer, key), "is required");
      ok = false;
    } else {
      ok = read_region(j[key], pointer_append(pointer, key), dims, *region, problems) && ok;
    }
  }
  if (j.contains("noise"))
    ok = read_noise(j["noise"], pointer_append(pointer, "noise"), dims, noise, problems) && ok;
  else
    noise = Eigen::VectorXd::Zero(dims);
  if (!ok) return invalid_with("invalid DMP", std::move(problems));
  auto dmp = primitives::DMP::create(basis, gains, std::move(weights), std::move(start), std::move(goal),
                                     std::move(noise));
  if (!dmp) {
    Error e = dmp.take_error();
    for (auto& p : e.problems) p.where = pointer + p.where;
    return invalid_with("invalid DMP", std::move(e.problems));
  }
  return primitives::PrimitivePtr(std::move(dmp).value());
}

// The canonical text written as dump() writes library_to_json's tree (compact, members in std::map
// order, the key order below), without building the tree: an inline library's content id is computed
// for every request that carries one. Numbers are nlohmann's own text (grisu2, "1.0" for integral
// values), since any other shortest form differs from it in some digits and would change every id.
class CanonicalText : public JsonWriter {
 public:
  using JsonWriter::JsonWriter;
  using JsonWriter::value;
  void value(double d) {
    char text[kRoom];
    raw({text, static_cast<std::size_t>(write_number(text, d) - text)});
  }
  void vector(const Eigen::VectorXd& v) {
    numbers(
        v.size(), [&v](Eigen::Index i) { return v[i]; },
        [](Eigen::Index, double) { return std::string_view(); }, [](Eigen::Index, Written) {});
  }
  // [[...], ...] of a covariance: an entry below the diagonal reuses its mirror's text, so a
  // symmetric matrix formats each number once. ProMP::create and DMP::create store covariances
  // symmetric bit for bit; the bits are compared anyway, so the text stays dump()'s for any matrix.
  void matrix(const Eigen::MatrixXd& m);

 private:
  // Room for one number: to_chars asks for 23 bytes after the sign, dump() gives it 64.
  static constexpr std::size_t kRoom = 64;
  static char* write_number(char* o, double d) {
    if (std::isfinite(d)) return nlohmann::detail::to_chars(o, o + kRoom, d);
    std::memcpy(o, "null", 4);
    return o + 4;
  }
  struct Written {  // a number's text in its row's
    std::uint32_t at = 0;
    std::uint32_t length = 0;
  };
  // "[a,b,...]" of n numbers, at(i) the i-th, written in place in row_ (room for the longest number
  // each) and appended at once. reuse(i, v) gives the text already in text() for entry i, or none;
  // wrote(i, w) learns where entry i's own text went, in this row's text.
  template <class At, class Reuse, class Wrote>
  void numbers(Eigen::Index n, At at, Reuse reuse, Wrote wrote);

  std::string row_;
  std::vector<Written> upper_;       // the text of each entry above a covariance's diagonal
  std::vector<std::size_t> row_at_;  // where each of its rows' text starts in text()
};

template <class At, class Reuse, class Wrote>
void CanonicalText::numbers(Eigen::Index n, At at, Reuse reuse, Wrote wrote) {
  row_.resize(2 + static_cast<std::size_t>(n) * (kRoom + 1));
  char* const begin = row_.data();
  char* o = begin;
  *o++ = '[';
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i > 0) *o++ = ',';
    const double v = at(i);
    if (const std::string_view same = reuse(i, v); !same.empty()) {
      std::memcpy(o, same.data(), same.size());
      o += same.size();
      continue;
    }
    char* const number = o;
    o = write_number(o, v);
    wrote(i, Written{static_cast<std::uint32_t>(number - begin), static_cast<std::uint32_t>(o - number)});
  }
  *o++ = ']';
  raw({begin, static_cast<std::size_t>(o - begin)});
}

void CanonicalText::matrix(const Eigen::MatrixXd& m) {
  const Eigen::Index rows = m.rows(), cols = m.cols();
  const bool square = rows == cols && rows > 1;
  // Upper-triangle index of (r, c), c > r, row by row.
  const auto upper_index = [rows](Eigen::Index r, Eigen::Index c) {
    return static_cast<std::size_t>(r * rows - r * (r + 1) / 2 + (c - r - 1));
  };
  if (square) {
    upper_.resize(static_cast<std::size_t>(rows * (rows - 1) / 2));
    row_at_.resize(static_cast<std::size_t>(rows));
  }
  begin_array();
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto reuse = [&](Eigen::Index c, double v) -> std::string_view {
      if (!square || c >= r || std::bit_cast<std::uint64_t>(v) != std::bit_cast<std::uint64_t>(m(c, r)))
        return {};
      const Written mirror = upper_[upper_index(c, r)];
      return {text().data() + row_at_[static_cast<std::size_t>(c)] + mirror.at, mirror.length};
    };
    const auto wrote = [&](Eigen::Index c, Written w) {
      if (square && c > r) upper_[upper_index(r, c)] = w;
    };
    const std::size_t before = text().size();
    numbers(
        cols, [&m, r](Eigen::Index c) { return m(r, c); }, reuse, wrote);
    if (square) row_at_[static_cast<std::size_t>(r)] = before + (r > 0 ? 1 : 0);  // after the ','
  }
  end_array();
}

void write_basis(CanonicalText& out, const primitives::GaussianBasis& basis) {
  out.begin_object();
  out.key("n");
  out.value(basis.n);
  out.key("overlap");
  out.value(basis.overlap);
  out.end_object();
}

void write_noise(CanonicalText& out, const Eigen::VectorXd& noise) {
  if (noise.size() > 0 && (noise.array() == noise[0]).all())
    out.value(noise[0]);
  else
    out.vector(noise);
}

// The members of primitive_to_json, in its tree's (sorted) order.
void write_primitive(CanonicalText& out, const primitives::Primitive& primitive) {
  out.begin_object();
  if (const auto* promp = dynamic_cast<const primitives::ProMP*>(&primitive)) {
    out.key("basis");
    write_basis(out, promp->basis());
    out.key("cov");
    out.matrix(promp->cov());
    out.key("mean");
    out.vector(promp->mean());
    out.key("noise");
    write_noise(out, promp->noise());
    out.key("type");
    out.value("promp");
  } else if (const auto* dmp = dynamic_cast<const primitives::DMP*>(&primitive)) {
    const auto region = [&out](const primitives::Gaussian& g) {
      out.begin_object();
      out.key("cov");
      out.matrix(g.cov);
      out.key("mean");
      out.vector(g.mean);
      out.end_object();
    };
    out.key("basis");
    write_basis(out, dmp->basis());
    out.key("gains");
    out.begin_object();
    out.key("alpha_phase");
    out.value(dmp->gains().alpha_phase);
    out.key("damping");
    out.value(dmp->gains().damping);
    out.key("stiffness");
    out.value(dmp->gains().stiffness);
    out.end_object();
    out.key("goal");
    region(dmp->goal());
    out.key("noise");
    write_noise(out, dmp->noise());
    out.key("start");
    region(dmp->start());
    out.key("type");
    out.value("dmp");
    out.key("weights");
    out.vector(dmp->weights());
  } else {
    out.key("type");
    out.value(primitive.type());
  }
  out.end_object();
}

// About the canonical text's length: 24 bytes a number, so the text is written without regrowing.
std::size_t canonical_size_hint(const primitives::Library& library) {
  std::size_t numbers = 0;
  for (const auto& [name, primitive] : library.primitives) {
    if (const auto* promp = dynamic_cast<const primitives::ProMP*>(primitive.get()))
      numbers += static_cast<std::size_t>(promp->cov().size() + promp->mean().size() + promp->noise().size());
    else if (const auto* dmp = dynamic_cast<const primitives::DMP*>(primitive.get()))
      numbers += static_cast<std::size_t>(dmp->weights().size() +
                                          2 * (dmp->goal().cov.size() + dmp->goal().mean.size()) +
                                          dmp->noise().size());
  }
  return 256 + 64 * library.primitives.size() + 24 * numbers;
}

}  // namespace

bool read_number(const json& j, const std::string& pointer, double& out, std::vector<Problem>& problems) {
  if (!j.is_number()) {
    add(problems, pointer, "must be a number");
    return false;
  }
  out = j.get<double>();
  if (!std::isfinite(out)) {
    add(problems, pointer, "must be finite");
    return false;
  }
  return true;
}

bool read_vector(const json& j, const std::string& pointer, Eigen::Index size, Eigen::VectorXd& out,
                 std::vector<Problem>& problems) {
  if (!j.is_array()) {
    add(problems, pointer, "must be an array of " + std::to_string(size) + " numbers");
    return false;
  }
  if (static_cast<Eigen::Index>(j.size()) != size) {
    add(problems, pointer, "must have " + std::to_string(size) + " entries, has " + std::to_string(j.size()));
    return false;
  }
  out.resize(size);
  std::size_t bad = 0;
  for (Eigen::Index i = 0; i < size; ++i) {
    const auto& v = j[static_cast<std::size_t>(i)];
    if (v.is_number() && std::isfinite(v.get<double>())) {
      out[i] = v.get<double>();
    } else if (++bad <= kMaxProblemsPerField) {
      add(problems, pointer_append(pointer, static_cast<std::size_t>(i)), "must be a finite number");
    }
  }
  return bad == 0;
}

bool read_matrix(const json& j, const std::string& pointer, Eigen::Index rows, Eigen::Index cols,
                 Eigen::MatrixXd& out, std::vector<Problem>& problems) {
  const std::string shape = std::to_string(rows) + " x " + std::to_string(cols);
  if (!j.is_array()) {
    add(problems, pointer, "must be a " + shape + " array of arrays");
    return false;
  }
  if (static_cast<Eigen::Index>(j.size()) != rows) {
    add(problems, pointer,
        "must have " + std::to_string(rows) + " rows (" + shape + "), has " + std::to_string(j.size()));
    return false;
  }
  out.resize(rows, cols);
  std::size_t bad = 0;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto& row = j[static_cast<std::size_t>(r)];
    const std::string row_pointer = pointer_append(pointer, static_cast<std::size_t>(r));
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols) {
      if (++bad <= kMaxProblemsPerField)
        add(problems, row_pointer, "must be an array of " + std::to_string(cols) + " numbers");
      continue;
    }
    for (Eigen::Index c = 0; c < cols; ++c) {
      const auto& v = row[static_cast<std::size_t>(c)];
      if (v.is_number() && std::isfinite(v.get<double>()))
        out(r, c) = v.get<double>();
      else if (++bad <= kMaxProblemsPerField)
        add(problems, pointer_append(row_pointer, static_cast<std::size_t>(c)), "must be a finite number");
    }
  }
  return bad == 0;
}

Expected<primitives::PrimitivePtr> primitive_from_json(const json& j, const std::vector<std::string>& dims,
                                                       const std::string& pointer) {
  std::vector<Problem> problems;
  if (!j.is_object()) {
    add(problems, pointer, "a primitive must be an object with a \"type\"");
    return invalid_with("invalid primitive", std::move(problems));
  }
  if (j.contains("dims")) {
    // A primitive may restate the library's dimensions; they must then be exactly those.
    const auto& d = j["dims"];
    if (!d.is_array() || d.size() != dims.size()) {
      add(problems, pointer_append(pointer, "dims"), "must equal the library's dims");
    } else {
      for (std::size_t i = 0; i < d.size(); ++i)
        if (!d[i].is_string() || d[i].get<std::string>() != dims[i])
          add(problems, pointer_append(pointer_append(pointer, "dims"), i),
              d[i].is_string() ? "unknown or misplaced dimension \"" + d[i].get<std::string>() + "\""
                               : "must be a string");
    }
    if (!problems.empty()) return invalid_with("invalid primitive", std::move(problems));
  }
  const auto type_it = j.find("type");
  if (type_it == j.end() || !type_it->is_string()) {
    add(problems, pointer_append(pointer, "type"), "is required: \"promp\" or \"dmp\"");
    return invalid_with("invalid primitive", std::move(problems));
  }
  const std::string type = type_it->get<std::string>();
  const int d = static_cast<int>(dims.size());
  if (type == "promp") return promp_from_json(j, d, pointer);
  if (type == "dmp") return dmp_from_json(j, d, pointer);
  add(problems, pointer_append(pointer, "type"),
      "unknown primitive type \"" + type + "\" (expected \"promp\" or \"dmp\")");
  return invalid_with("invalid primitive", std::move(problems));
}

json primitive_to_json(const primitives::Primitive& primitive) {
  if (const auto* promp = dynamic_cast<const primitives::ProMP*>(&primitive)) {
    return json{{"type", "promp"},
                {"basis", {{"n", promp->basis().n}, {"overlap", promp->basis().overlap}}},
                {"mean", vector_json(promp->mean())},
                {"cov", matrix_json(promp->cov())},
                {"noise", noise_json(promp->noise())}};
  }
  if (const auto* dmp = dynamic_cast<const primitives::DMP*>(&primitive)) {
    const auto region = [](const primitives::Gaussian& g) {
      return json{{"mean", vector_json(g.mean)}, {"cov", matrix_json(g.cov)}};
    };
    return json{{"type", "dmp"},
                {"basis", {{"n", dmp->basis().n}, {"overlap", dmp->basis().overlap}}},
                {"gains",
                 {{"stiffness", dmp->gains().stiffness},
                  {"damping", dmp->gains().damping},
                  {"alpha_phase", dmp->gains().alpha_phase}}},
                {"weights", vector_json(dmp->weights())},
                {"start", region(dmp->start())},
                {"goal", region(dmp->goal())},
                {"noise", noise_json(dmp->noise())}};
  }
  return json{{"type", std::string(primitive.type())}};
}

Expected<primitives::Library> library_model_from_json(const json& j) {
  std::vector<Problem> problems;
  if (!j.is_object()) {
    add(problems, "", "a library must be an object {\"name\", \"dims\", \"primitives\"}");
    return invalid_with("invalid library", std::move(problems));
  }
  primitives::Library model;
  if (j.contains("name")) {
    if (j["name"].is_string())
      model.name = j["name"].get<std::string>();
    else
      add(problems, "/name", "must be a string");
  }
  const auto dims_it = j.find("dims");
  if (dims_it == j.end()) {
    add(problems, "/dims", "is required: an array of dimension names");
  } else if (!dims_it->is_array() || dims_it->empty()) {
    add(problems, "/dims", "must be a non-empty array of dimension names");
  } else if (dims_it->size() > primitives::limits::kMaxDims) {
    add(problems, "/dims",
        "more than " + std::to_string(primitives::limits::kMaxDims) + " dimensions (limit)");
  } else {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < dims_it->size(); ++i) {
      const auto& d = (*dims_it)[i];
      if (!d.is_string() || d.get<std::string>().empty()) {
        add(problems, pointer_append("/dims", i), "must be a non-empty string");
      } else if (!seen.insert(d.get<std::string>()).second) {
        add(problems, pointer_append("/dims", i),
            "duplicate dimension name \"" + d.get<std::string>() + "\"");
      } else {
        model.dims.push_back(d.get<std::string>());
      }
    }
  }
  const auto prims_it = j.find("primitives");
  if (prims_it == j.end()) {
    add(problems, "/primitives", "is required: an object from name to primitive");
  } else if (!prims_it->is_object()) {
    add(problems, "/primitives", "must be an object from name to primitive");
  } else if (prims_it->size() > primitives::limits::kMaxPrimitives) {
    add(problems, "/primitives",
        "more than " + std::to_string(primitives::limits::kMaxPrimitives) + " primitives (limit)");
  } else if (problems.empty()) {
    for (auto it = prims_it->begin(); it != prims_it->end(); ++it) {
      const std::string pointer = pointer_append("/primitives", it.key());
      if (it.key().empty()) {
        add(problems, pointer, "a primitive needs a non-empty name");
        continue;
      }
      auto primitive = primitive_from_json(it.value(), model.dims, pointer);
      if (!primitive) {
        Error e = primitive.take_error();
        for (auto& p : e.problems) problems.push_back(std::move(p));
        continue;
      }
      model.primitives.emplace(it.key(), std::move(primitive).value());
    }
  }
  if (!problems.empty()) return invalid_with("invalid library", std::move(problems));
  return model;
}

Expected<std::shared_ptr<const primitives::Library>> library_from_json(const json& j) {
  auto model = library_model_from_json(j);
  if (!model) return model.take_error();
  std::string id = library_content_id(*model);
  return primitives::prepare(std::move(model).value(), std::move(id));
}

std::string canonical_library_text(const primitives::Library& library) {
  CanonicalText out(canonical_size_hint(library));
  out.begin_object();
  out.key("dims");
  out.begin_array();
  for (const auto& d : library.dims) out.value(d);
  out.end_array();
  out.key("name");
  out.value(library.name);
  out.key("primitives");
  out.begin_object();
  for (const auto& [name, primitive] : library.primitives) {
    out.key(name);
    write_primitive(out, *primitive);
  }
  out.end_object();
  out.end_object();
  return out.take();
}

std::string library_content_id(const primitives::Library& library) {
  return sha256_hex(canonical_library_text(library));
}

json library_to_json(const primitives::Library& library) {
  json primitives = json::object();
  for (const auto& [name, primitive] : library.primitives) primitives[name] = primitive_to_json(*primitive);
  return json{{"name", library.name}, {"dims", library.dims}, {"primitives", std::move(primitives)}};
}

Expected<primitives::Point> point_from_json(const json& point, const std::vector<std::string>& dims,
                                            const std::string& pointer) {
  std::vector<Problem> problems;
  if (!point.is_object()) {
    add(problems, pointer, "a point must be an object from dimension name to number");
    return invalid_with("invalid point", std::move(problems));
  }
  std::vector<std::pair<int, double>> given;
  for (auto it = point.begin(); it != point.end(); ++it) {
    const std::string where = pointer_append(pointer, it.key());
    int index = -1;
    for (std::size_t i = 0; i < dims.size(); ++i)
      if (dims[i] == it.key()) index = static_cast<int>(i);
    if (index < 0) {
      add(problems, where, "unknown dimension \"" + it.key() + "\"");
      continue;
    }
    double v = 0;
    if (read_number(it.value(), where, v, problems)) given.emplace_back(index, v);
  }
  if (!problems.empty()) return invalid_with("invalid point", std::move(problems));
  return primitives::point_from(std::move(given));
}

json point_to_json(const Eigen::VectorXd& full_state, const std::vector<std::string>& dims) {
  json p = json::object();
  for (std::size_t i = 0; i < dims.size() && static_cast<Eigen::Index>(i) < full_state.size(); ++i)
    p[dims[i]] = full_state[static_cast<Eigen::Index>(i)];
  return p;
}

json trajectory_to_json(const primitives::Trajectory& t, const std::vector<std::string>& dims) {
  json mean = json::object(), std_dev = json::object();
  for (std::size_t i = 0; i < dims.size() && static_cast<Eigen::Index>(i) < t.mean.cols(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    mean[dims[i]] = vector_json(t.mean.col(c));
    std_dev[dims[i]] = vector_json(t.std.col(c));
  }
  return json{{"phase", t.phase}, {"mean", std::move(mean)}, {"std", std::move(std_dev)}};
}

}  // namespace mpseq::api
