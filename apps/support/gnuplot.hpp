#pragma once
/// @file
/// Plots through gnuplot (Debian's gnuplot-nox, pngcairo terminal).
#include <string>

namespace srw::apps {

/// True when a gnuplot executable is on the PATH.
bool haveGnuplot();

/// Runs a gnuplot script (the caller sets terminal and output). Returns
/// false, with the reason in `error`, when gnuplot is missing or fails; a
/// missing plot is reported, never fatal to a run.
bool runGnuplot(const std::string& script, std::string& error);

}  // namespace srw::apps
