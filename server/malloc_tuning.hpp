#pragma once
// glibc's malloc keeps 7 freed chunks per size in each thread's cache by default; beyond that a
// free takes the arena's lock. An evaluation frees hundreds of same-sized Eigen temporaries, and the
// connection threads free what the pool threads allocated, so under load the arenas' locks and
// their consolidation are a tenth of a move's server time. 200 per size cut a move's server CPU by
// 5–25 % at 32 connections (bench/RESULTS.md), for half a MiB more resident memory. The count is a
// tunable glibc reads only at start (GLIBC_TUNABLES; there is no mallopt for it), so `serve`
// re-executes itself once with it set, unless the operator set a tcache count of their own.
namespace mpseq::server {

inline constexpr int kTcacheCount = 200;

// Before anything else in main: returns only when no re-execution is needed or it failed (the
// server then runs with glibc's defaults). MPSEQ_MALLOC_TUNING=off turns it off; set it when
// running `serve` under valgrind, which does not follow the re-execution without
// --trace-children=yes.
void tune_malloc(int argc, char** argv);

// What the running process has, for the configuration logged at start ("glibc default", or the value).
const char* malloc_tuning_in_effect();

}  // namespace mpseq::server
