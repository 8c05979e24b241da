#include "apps/support/app_main.hpp"

#include <iostream>

#include "core/input_error.hpp"

namespace srw::apps {

int runApp(const char* app_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << app_name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << app_name << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << app_name << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the usage error
    return code == 0 ? kExitOk : kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace srw::apps
