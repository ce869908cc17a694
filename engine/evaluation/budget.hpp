#pragma once
// The bounds of one request: symbol evaluations, wall time and the caller's cancel flag, checked at
// every evaluation so that no search outlives them. The time comes from the caller's clock
// (Control::clock), never from the system directly.
#include <atomic>
#include <chrono>
#include <cstdint>

#include "engine/core/clock.hpp"
#include "engine/evaluation/request.hpp"
#include "engine/evaluation/result.hpp"

namespace mpseq::evaluation {

class Budget {
 public:
  Budget(const Options& options, const Control& control)
      : max_evaluations_(options.max_evaluations),
        control_(control),
        clock_(control.clock ? *control.clock : steady_clock()),
        start_(clock_.now()),
        deadline_(start_ + std::chrono::duration_cast<Clock::time_point::duration>(
                               std::chrono::duration<double, std::milli>(options.deadline_ms))) {}

  // Accounts one symbol evaluation; false (and bound() says why) once a bound is hit.
  bool spend() {
    if (bound_ != Bound::none) return false;
    if (evaluations_ >= max_evaluations_) return stop(Bound::max_evaluations);
    ++evaluations_;
    if ((evaluations_ & 15u) == 0) publish();
    if (control_.cancel && control_.cancel->load(std::memory_order_relaxed)) return stop(Bound::cancelled);
    if (clock_.now() >= deadline_) return stop(Bound::deadline);
    return true;
  }

  Bound bound() const { return bound_; }
  std::uint64_t evaluations() const { return evaluations_; }
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(clock_.now() - start_).count();
  }
  void publish() {
    if (!control_.progress) return;
    control_.progress->fetch_add(evaluations_ - published_, std::memory_order_relaxed);
    published_ = evaluations_;
  }

 private:
  bool stop(Bound bound) {
    bound_ = bound;
    return false;
  }

  std::uint64_t max_evaluations_;
  Control control_;
  const Clock& clock_;
  Clock::time_point start_;
  Clock::time_point deadline_;
  std::uint64_t evaluations_ = 0;
  std::uint64_t published_ = 0;
  Bound bound_ = Bound::none;
};

}  // namespace mpseq::evaluation
