#pragma once
// Wall-clock budgets in tests. A budget a test gives a call (a plan's
// --time-budget, a tuner's max_wall_time) is there so that the call ends,
// not to time it (speed is benchmarked, never asserted). Under
// AddressSanitizer + UndefinedBehaviorSanitizer (`make sanitize`) our own
// code runs about 20x slower (tests/CMakeLists.txt has the measurement), so
// a budget that Release meets with room would turn into a time-out status
// there: the same machine behaving like a much slower one. Such budgets,
// and the slack of tests that check a budget is kept, scale by this factor.
// A test whose subject is an expiring budget keeps its small budgets as
// they are and scales only its slack.
namespace srw::testing {

#ifdef SRW_SANITIZED_BUILD
constexpr double kWallTimeScale = 20.0;
#else
constexpr double kWallTimeScale = 1.0;
#endif

/// `seconds` of wall time as this build needs it.
constexpr double wallTimeBudget(double seconds) { return seconds * kWallTimeScale; }

}  // namespace srw::testing
