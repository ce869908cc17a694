#include "server/malloc_tuning.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace mpseq::server {
namespace {

constexpr const char* kMarker = "MPSEQ_MALLOC_TUNED";  // set for the re-executed process: no loop

bool sets_tcache_count(const char* tunables) {
  return tunables && std::strstr(tunables, "glibc.malloc.tcache_count") != nullptr;
}

}  // namespace

void tune_malloc(int argc, char** argv) {
#if defined(__GLIBC__) && defined(__linux__)
  if (argc < 2 || std::strcmp(argv[1], "serve") != 0) return;  // one-shot commands: not worth it
  if (std::getenv(kMarker)) return;
  if (const char* off = std::getenv("MPSEQ_MALLOC_TUNING"); off && std::strcmp(off, "off") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (sets_tcache_count(tunables)) return;  // the operator's choice
  const std::optional<std::string> before = tunables ? std::optional<std::string>(tunables) : std::nullopt;
  std::string value = before && !before->empty() ? *before + ":" : std::string();
  value += "glibc.malloc.tcache_count=" + std::to_string(kTcacheCount);
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0 && setenv(kMarker, "1", 1) == 0)
    execv("/proc/self/exe", argv);
  // Still here: the re-execution failed. Run untuned, with the environment as it was, so the
  // configuration line says "glibc default" rather than a count this process never read.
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
    if (!sets_tcache_count(tunables)) return std::string("glibc default");
    const char* at = std::strstr(tunables, "glibc.malloc.tcache_count=");
    const char* end = std::strchr(at, ':');
    return std::string(at, end ? end : at + std::strlen(at));
  }();
  return in_effect.c_str();
}

}  // namespace mpseq::server
