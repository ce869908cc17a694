#include "server/malloc_tuning.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace mpseq::server {
namespace {

constexpr const char* kMarker = "MPSEQ_MALLOC_TUNED";  // set for the re-executed process: no loop
constexpr std::string_view kMallocPrefix = "glibc.malloc.";

// The items of a colon-separated GLIBC_TUNABLES value ("glibc.malloc.arena_max=2", ...).
std::vector<std::string_view> tunable_items(std::string_view tunables) {
  std::vector<std::string_view> items;
  while (!tunables.empty()) {
    const auto colon = tunables.find(':');
    items.push_back(tunables.substr(0, colon));
    if (colon == std::string_view::npos) break;
    tunables.remove_prefix(colon + 1);
  }
  return items;
}

// Whether `tunables` set `name` (e.g. "glibc.malloc.arena_max").
bool sets(std::string_view tunables, std::string_view name) {
  for (const auto item : tunable_items(tunables))
    if (item.size() > name.size() && item.starts_with(name) && item[name.size()] == '=') return true;
  return false;
}

}  // namespace

std::string serve_tunables(const char* tunables, unsigned cores) {
  std::string value = tunables ? tunables : "";
  const std::string ours[] = {
      "glibc.malloc.tcache_count=" + std::to_string(kTcacheCount),
      "glibc.malloc.arena_max=" + std::to_string(std::max<unsigned>(cores, kMinArenas)),
      "glibc.malloc.hugetlb=1"};
  for (const auto& tunable : ours) {
    const std::string_view name = std::string_view(tunable).substr(0, tunable.find('='));
    if (sets(value, name)) continue;
    value += (value.empty() ? "" : ":") + tunable;
  }
  return value;
}

void tune_malloc(int argc, char** argv) {
#if defined(__GLIBC__) && defined(__linux__)
  if (argc < 2 || std::strcmp(argv[1], "serve") != 0) return;  // one-shot commands: not worth it
  if (std::getenv(kMarker)) return;
  if (const char* off = std::getenv("MPSEQ_MALLOC_TUNING"); off && std::strcmp(off, "off") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> before = tunables ? std::optional<std::string>(tunables) : std::nullopt;
  const std::string value = serve_tunables(tunables, std::thread::hardware_concurrency());
  if (value == before.value_or("")) return;  // the operator set all three
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0 && setenv(kMarker, "1", 1) == 0)
    execv("/proc/self/exe", argv);
  // Still here: the re-execution failed. Run untuned, with the environment as it was, so the
  // configuration line says what this process really read.
  if (before)
    setenv("GLIBC_TUNABLES", before->c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
  unsetenv(kMarker);
#else
  (void)argc;
  (void)argv;
#endif
}

const char* malloc_tuning_in_effect() {
  static const std::string in_effect = [] {
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    std::string malloc;
    for (const auto item : tunable_items(tunables ? tunables : ""))
      if (item.starts_with(kMallocPrefix)) malloc += (malloc.empty() ? "" : ":") + std::string(item);
    return malloc.empty() ? std::string("glibc default") : malloc;
  }();
  return in_effect.c_str();
}

}  // namespace mpseq::server
