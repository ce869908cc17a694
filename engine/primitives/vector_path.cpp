#include "engine/primitives/vector_path.hpp"

namespace mpseq::primitives {

bool vector_path_available(VectorPath path) {
  switch (path) {
    case VectorPath::scalar:
      return true;
    case VectorPath::sse2:
#if defined(__SSE2__)
      return true;
#else
      return false;
#endif
    case VectorPath::avx:
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
      return __builtin_cpu_supports("avx");
#else
      return false;
#endif
  }
  return false;
}

VectorPath widest_vector_path() {
  static const VectorPath widest = vector_path_available(VectorPath::avx)    ? VectorPath::avx
                                   : vector_path_available(VectorPath::sse2) ? VectorPath::sse2
                                                                             : VectorPath::scalar;
  return widest;
}

const char* to_string(VectorPath path) {
  switch (path) {
    case VectorPath::scalar:
      return "scalar";
    case VectorPath::sse2:
      return "sse2";
    case VectorPath::avx:
      return "avx";
  }
  return "unknown";
}

}  // namespace mpseq::primitives
