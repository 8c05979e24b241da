#pragma once
/// @file
/// A wall-clock deadline shared by the stages of one call, so that a time
/// budget bounds the whole call rather than the stages that happen to count
/// it. Stages poll `expired()` at points a few milliseconds apart; a stage
/// that can only be stopped from a callback (a simulation's progress hook)
/// throws DeadlineExpired from it.
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

namespace srw {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  /// No deadline.
  Deadline() = default;
  /// `budget` seconds from now (infinite: no deadline).
  explicit Deadline(double budget) : start_(Clock::now()), budget_(budget) {}

  double budget() const { return budget_; }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  /// [s], never negative; infinite without a deadline.
  double remaining() const {
    if (budget_ == std::numeric_limits<double>::infinity()) return budget_;
    const double left = budget_ - elapsed();
    return left > 0.0 ? left : 0.0;
  }
  bool expired() const { return remaining() <= 0.0; }

 private:
  Clock::time_point start_ = Clock::now();
  double budget_ = std::numeric_limits<double>::infinity();
};

/// Thrown from inside a stage that cannot poll (a callback) when the
/// deadline has passed; the stage's caller turns it into a status.
class DeadlineExpired : public std::runtime_error {
 public:
  explicit DeadlineExpired(const std::string& where) : std::runtime_error("time budget ran out in " + where) {}
};

}  // namespace srw
