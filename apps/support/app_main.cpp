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

}  // namespace srw::apps
