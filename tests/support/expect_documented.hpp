#pragma once
// Assertions of documented figures (tests/support/documented_figures.hpp)
// with the tolerance rules that file states, so every test applies them the
// same way. Use as EXPECT_TRUE(documented::sameTime(measured, kFigure)).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/documented_figures.hpp"

namespace srw::documented {

inline ::testing::AssertionResult within(double measured, double documented, double tolerance, const char* rule) {
  if (std::abs(measured - documented) <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "measured " << measured << ", documented " << documented << " (" << rule
                                       << ": +-" << tolerance << ")";
}

/// A time: one control period.
inline ::testing::AssertionResult sameTime(double measured_s, double documented_s) {
  return within(measured_s, documented_s, kTimeTolerance, "a control period");
}

/// A ratio or a physical magnitude: 1e-3 relative.
inline ::testing::AssertionResult sameRelative(double measured, double documented) {
  return within(measured, documented, kRelativeTolerance * std::abs(documented), "1e-3 relative");
}

/// A fraction of the paper run's control intervals: one interval.
inline ::testing::AssertionResult sameFraction(double measured, double documented) {
  return within(measured, documented, kFractionTolerance, "one control interval");
}

/// An error: at round-off to a decade, otherwise 1e-3 relative.
inline ::testing::AssertionResult sameError(double measured, double documented) {
  if (documented >= kRoundOff) return sameRelative(measured, documented);
  if (measured > 0.0 && std::abs(std::log10(measured / documented)) <= 1.0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "measured " << measured << ", documented " << documented
                                       << " (at round-off: within a decade)";
}

}  // namespace srw::documented
