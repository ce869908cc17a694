#pragma once
// glibc's malloc, tuned for a server whose connection threads read bodies of up to 8 MiB into
// documents of a few hundred MB while a small pool evaluates, by three tunables glibc reads only
// at start (GLIBC_TUNABLES; there is no mallopt for them), so `serve` re-executes itself once with
// them set. Each is left as the operator set it, if they did.
// - tcache_count 200: glibc keeps 7 freed chunks per size in each thread's cache by default;
//   beyond that a free takes the arena's lock. An evaluation frees hundreds of same-sized Eigen
//   temporaries, and the connection threads free what the pool threads allocated, so under load
//   the arenas' locks and their consolidation are a tenth of a move's server time. 200 per size cut
//   a move's server CPU by 5-25 % at 32 connections (bench/RESULTS.md), for half a MiB more memory.
// - arena_max = the core count (at least 2): by default glibc gives up to 8 arenas per core to
//   the 64 connection threads, each keeps what its largest request left free, and the next large
//   request lands on another arena and faults its memory in afresh (a page fault is dear on a VM:
//   a third of an 8 MiB body's time). With as many arenas as cores a large request reuses the
//   memory an earlier one freed, and what the process keeps after large requests is bounded by
//   the arenas' peak, not 8 x cores of them (2.8 GB -> 0.7 GB after bench/large_bodies.py).
//   The price is the arenas' locks: a tic-tac-toe move at 32 connections costs 8 % more CPU. Two
//   per core halve that but leave the first large bodies over a second (bench/RESULTS.md).
// - hugetlb 1: the arenas' memory is advised for transparent huge pages (where the kernel leaves
//   them to madvise), one fault per 2 MiB instead of per 4 KiB.
#include <string>

namespace mpseq::server {

inline constexpr int kTcacheCount = 200;
inline constexpr int kMinArenas = 2;

// Before anything else in main: returns only when no re-execution is needed or it failed (the
// server then runs with glibc's defaults). MPSEQ_MALLOC_TUNING=off turns it off; set it when
// running `serve` under valgrind, which does not follow the re-execution without
// --trace-children=yes.
void tune_malloc(int argc, char** argv);

// GLIBC_TUNABLES for `serve`: the operator's `tunables` (null: none) followed by each of the three
// above that they did not set, for a machine of `cores` cores. Equal to `tunables` when nothing is
// missing.
std::string serve_tunables(const char* tunables, unsigned cores);

// What the running process has, for the configuration logged at start: the glibc.malloc tunables
// of its GLIBC_TUNABLES, or "glibc default".
const char* malloc_tuning_in_effect();

}  // namespace mpseq::server
