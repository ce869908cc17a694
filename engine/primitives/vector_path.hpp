#pragma once
// The instruction set the dense kernels (covariance downdate, quadratic forms, column
// combinations) run on. Every path keeps each entry's order of operations, so all paths give the
// same bits: a wider path only computes more entries at once. The kernels multiply and add
// separately, except the covariance downdate, which fuses them everywhere (a fused multiply-add is
// correctly rounded, so std::fma on the scalar path matches the AVX2 instruction). Results therefore
// do not depend on the CPU, only the speed does.
namespace mpseq::primitives {

enum class VectorPath { scalar, sse2, avx };

// The widest path this CPU runs: avx when it has AVX, sse2 on any other x86-64, else scalar.
// Checked once per process.
VectorPath widest_vector_path();

// Whether `path` can run on this CPU (scalar always can).
bool vector_path_available(VectorPath path);

const char* to_string(VectorPath path);

}  // namespace mpseq::primitives
