#pragma once
// Where a bounded computation reads the time. The engine never asks the system for it: the caller
// passes a clock with the request's control, so deadlines follow the caller's clock and a test can
// drive them deterministically.
#include <chrono>

namespace mpseq {

class Clock {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  virtual ~Clock() = default;
  virtual time_point now() const = 0;
};

// The system's monotonic clock, what the api and server edges run requests on.
const Clock& steady_clock();

}  // namespace mpseq
