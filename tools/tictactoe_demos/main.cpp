// tictactoe_demos: writes the tic-tac-toe primitive library from seeded synthetic demonstrations,
// learned with mpseq's own ProMP learning (engine/primitives/learning.hpp).
//
//   tictactoe_demos --out examples/tictactoe/library.json    rebuild the committed library
//   tictactoe_demos --check examples/tictactoe/library.json  exit 1 unless a rebuild equals it
//   tictactoe_demos --demos-dir DIR                          also write DIR/<primitive>.json in the
//                                                            format of `mpseq learn --demos`
// Options: --seed S (default 2018, the paper's year), --basis N (default 15).
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/library_json.hpp"
#include "engine/primitives/learning.hpp"
#include "engine/tasks/tictactoe/demonstrations.hpp"

namespace {

using nlohmann::json;
namespace ttt = mpseq::tasks::tictactoe;
namespace prim = mpseq::primitives;

struct Options {
  std::uint64_t seed = 2018;
  int basis = 15;  // 10 functions fit the steep lift and descent only to ~1 cm; 15 to a few mm
  std::string out, check, demos_dir;
};

std::vector<std::string> dim_names() {
  return {ttt::kDimNames.begin(), ttt::kDimNames.end()};
}

json demonstrations_json(const std::vector<ttt::Demonstration>& demos, int basis) {
  json list = json::array();
  for (const auto& d : demos) {
    json points = json::array();
    for (const auto& p : d.points) points.push_back(json(std::vector<double>(p.begin(), p.end())));
    list.push_back({{"time", d.time}, {"points", std::move(points)}});
  }
  return {{"dims", dim_names()}, {"basis", {{"n", basis}}}, {"demonstrations", std::move(list)}};
}

mpseq::Expected<prim::Library> build_library(const Options& o) {
  const auto demos = ttt::make_demonstrations(ttt::standard_layout(), o.seed);
  prim::Library library;
  library.name = "tictactoe";
  library.dims = dim_names();
  prim::LearnOptions learn;
  learn.basis.n = o.basis;
  for (const auto& [name, list] : demos) {
    std::vector<prim::Demonstration> converted;
    for (const auto& d : list) {
      prim::Demonstration c;
      c.time = Eigen::Map<const Eigen::VectorXd>(d.time.data(), static_cast<Eigen::Index>(d.time.size()));
      c.points.resize(static_cast<Eigen::Index>(d.points.size()), ttt::kDims);
      for (std::size_t i = 0; i < d.points.size(); ++i)
        for (int k = 0; k < ttt::kDims; ++k) c.points(static_cast<Eigen::Index>(i), k) = d.points[i][k];
      converted.push_back(std::move(c));
    }
    auto promp = prim::learn_promp(converted, ttt::kDims, learn);
    if (!promp) return promp.error();
    library.primitives[name] = *promp;
    if (!o.demos_dir.empty()) {
      std::ofstream f(o.demos_dir + "/" + name + ".json");
      f << demonstrations_json(list, o.basis).dump() << '\n';
      if (!f) return mpseq::Error::invalid("cannot write " + o.demos_dir + "/" + name + ".json");
    }
  }
  return library;
}

// One primitive a line, so that a diff of the committed file shows which primitive changed.
std::string format_library(const json& j) {
  std::ostringstream s;
  s << "{\n  \"name\": " << j["name"].dump() << ",\n  \"dims\": " << j["dims"].dump()
    << ",\n  \"primitives\": {";
  bool first = true;
  for (const auto& [name, p] : j["primitives"].items()) {
    s << (first ? "\n" : ",\n") << "    " << json(name).dump() << ": " << p.dump();
    first = false;
  }
  s << "\n  }";
  for (const auto& [key, value] : j.items())
    if (key != "name" && key != "dims" && key != "primitives")
      s << ",\n  " << json(key).dump() << ": " << value.dump();
  s << "\n}\n";
  return s.str();
}

// Numbers agree to 1e-9 relative (or 1e-12 absolute): the same arithmetic on another machine or
// compiler may round the last bits differently.
bool same(const json& a, const json& b, const std::string& where, std::string& diff) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (std::abs(x - y) <= 1e-12 + 1e-9 * std::max(std::abs(x), std::abs(y))) return true;
    diff = where + ": " + a.dump() + " != " + b.dump();
    return false;
  }
  if (a.type() != b.type() || a.size() != b.size()) {
    diff = where + ": different shape";
    return false;
  }
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) {
        diff = where + "/" + k + ": missing";
        return false;
      }
      if (!same(v, b[k], where + "/" + k, diff)) return false;
    }
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same(a[i], b[i], where + "/" + std::to_string(i), diff)) return false;
    return true;
  }
  if (a != b) diff = where + ": " + a.dump() + " != " + b.dump();
  return a == b;
}

int run(const Options& o) {
  auto library = build_library(o);
  if (!library) {
    std::cerr << "tictactoe_demos: learning failed: " << library.error().message << '\n';
    return 1;
  }
  const json built = mpseq::api::library_to_json(*library);
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << format_library(built);
    if (!f) {
      std::cerr << "tictactoe_demos: cannot write " << o.out << '\n';
      return 1;
    }
    std::cout << "wrote " << o.out << " (" << library->primitives.size() << " primitives, seed " << o.seed
              << ")\n";
  }
  if (!o.check.empty()) {
    std::ifstream f(o.check);
    const json committed = json::parse(f, nullptr, false);
    if (committed.is_discarded()) {
      std::cerr << "tictactoe_demos: " << o.check << " is not JSON\n";
      return 1;
    }
    std::string diff;
    if (!same(committed, built, "", diff)) {
      std::cerr << "tictactoe_demos: " << o.check << " differs from a rebuild: " << diff
                << "\n  rebuild it with: tictactoe_demos --out " << o.check << '\n';
      return 1;
    }
    std::cout << o.check << " equals a rebuild from seed " << o.seed << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "tictactoe_demos: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--out")
        o.out = value();
      else if (a == "--check")
        o.check = value();
      else if (a == "--demos-dir")
        o.demos_dir = value();
      else if (a == "--seed")
        o.seed = std::stoull(value());
      else if (a == "--basis")
        o.basis = std::stoi(value());
      else {
        std::cerr << "usage: tictactoe_demos [--out FILE] [--check FILE] [--demos-dir DIR] [--seed S] "
                     "[--basis N]\n";
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "tictactoe_demos: " << a << " needs a number\n";
      return 2;
    }
  }
  if (o.out.empty() && o.check.empty() && o.demos_dir.empty()) {
    std::cerr << "tictactoe_demos: nothing to do (give --out, --check or --demos-dir)\n";
    return 2;
  }
  return run(o);
}
