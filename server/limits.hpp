#pragma once
// The server's fixed limits, the only place these numbers are written; the limits a flag sets
// (--max-body, --threads, --queue, timeouts) have their defaults in config.hpp; the factor of
// --queue's default and the bounds of mpseq induce --time-limit are here.
#include <cstddef>
#include <cstdint>

namespace mpseq::server::limits {

// A longer path answers 414 before routing: httplib's regex router recurses once per byte of it.
inline constexpr std::size_t kMaxPathBytes = 1024;
// Connections the kernel holds before accept (httplib's own 5 lost bursts of clients' SYNs).
inline constexpr int kListenBacklog = 1024;
inline constexpr std::uintmax_t kMaxStaticFileBytes = 16u << 20;  // a file of the web UI
// --queue's default is the larger of kQueuePerThread x --threads and half the connection threads.
inline constexpr int kQueuePerThread = 4;
// mpseq induce --time-limit: its default, and the longest accepted (a day), in seconds.
inline constexpr double kInduceTimeLimitSeconds = 60.0;
inline constexpr double kMaxInduceTimeLimitSeconds = 86'400.0;

}  // namespace mpseq::server::limits
