/// @file The last-resort handler of every program's main().

#include "daemon/options/last_resort.h"

#include <exception>
#include <iostream>
#include <new>

namespace uvd::options {

int run_main(const char* program, const std::function<int()>& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc& e) {
    std::cerr << program << ": error: out of memory (" << e.what() << ")" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << std::endl;
  } catch (...) {
    std::cerr << program << ": error: unknown exception" << std::endl;
  }
  return kUnexpectedErrorExit;
}

}  // namespace uvd::options
