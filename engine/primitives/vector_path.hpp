#pragma once
// The instruction set the dense kernels (covariance downdate, quadratic forms) run on. Every path
// multiplies and adds separately, never fused, and keeps each entry's order of operations, so all
// paths give the same bits: a wider path only computes more entries at once. Results therefore do
// not depend on the CPU, only the speed does.
namespace mpseq::primitives {

enum class VectorPath { scalar, sse2, avx };

// The widest path this CPU runs: avx when it has AVX, sse2 on any other x86-64, else scalar.
// Checked once per process.
VectorPath widest_vector_path();

// Whether `path` can run on this CPU (scalar always can).
bool vector_path_available(VectorPath path);

const char* to_string(VectorPath path);

}  // namespace mpseq::primitives
