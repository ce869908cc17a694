// tictactoe_demos: writes the tic-tac-toe primitive library from seeded synthetic demonstrations,
// learned with mpseq's own ProMP learning (engine/primitives/learning.hpp).
//
//   tictactoe_demos --out examples/tictactoe/library.json    rebuild the committed library
//   tictactoe_demos --check examples/tictactoe/library.json  exit 1 unless a rebuild equals it
//   tictactoe_demos --demos-dir DIR                          also write DIR/<primitive>.json in the
//                                                            format of `mpseq learn --demos`
// Options: --seed S (default 2018, the paper's year), --basis N (default 15).
#include <cstdint>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "api/demonstrations_json.hpp"
#include "api/library_file.hpp"
#include "engine/primitives/learning.hpp"
#include "engine/tasks/tictactoe/demonstrations.hpp"

namespace {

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

mpseq::Expected<prim::Library> build_library(const Options& o) {
  const auto demos = ttt::make_demonstrations(ttt::standard_layout(), o.seed);
  prim::Library library;
  library.name = "tictactoe";
  library.dims = dim_names();
  prim::LearnOptions learn;
  learn.basis.n = o.basis;
  for (const auto& [name, list] : demos) {
    std::vector<prim::MovementRecording> converted;
    for (const auto& d : list) {
      prim::MovementRecording c;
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
      f << mpseq::api::demonstrations_text(converted, library.dims, o.basis) << '\n';
      if (!f) return mpseq::Error::invalid("cannot write " + o.demos_dir + "/" + name + ".json");
    }
  }
  return library;
}

int run(const Options& o) {
  auto library = build_library(o);
  if (!library) {
    std::cerr << "tictactoe_demos: learning failed: " << library.error().message << '\n';
    return 1;
  }
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << mpseq::api::library_file_text(*library);
    if (!f) {
      std::cerr << "tictactoe_demos: cannot write " << o.out << '\n';
      return 1;
    }
    std::cout << "wrote " << o.out << " (" << library->primitives.size() << " primitives, seed " << o.seed
              << ")\n";
  }
  if (!o.check.empty()) {
    std::ifstream f(o.check, std::ios::binary);
    std::stringstream committed;
    committed << f.rdbuf();
    const auto diff = mpseq::api::library_file_difference(committed.str(), *library);
    if (!diff) {
      std::cerr << "tictactoe_demos: " << o.check << " " << diff.error().message << '\n';
      return 1;
    }
    if (*diff) {
      std::cerr << "tictactoe_demos: " << o.check << " differs from a rebuild: " << **diff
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
