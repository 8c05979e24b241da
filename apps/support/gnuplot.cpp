#include "apps/support/gnuplot.hpp"

#include <cstdio>
#include <cstdlib>

namespace srw::apps {

bool haveGnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

bool runGnuplot(const std::string& script, std::string& error) {
  if (!haveGnuplot()) {
    error = "gnuplot not found (install gnuplot-nox); plots skipped";
    return false;
  }
  FILE* pipe = popen("gnuplot 2>&1 > /dev/null", "w");
  if (!pipe) {
    error = "cannot start gnuplot";
    return false;
  }
  std::fwrite(script.data(), 1, script.size(), pipe);
  const int status = pclose(pipe);
  if (status != 0) {
    error = "gnuplot failed (exit status " + std::to_string(status) + ")";
    return false;
  }
  return true;
}

}  // namespace srw::apps
