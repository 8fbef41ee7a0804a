#pragma once
// The message of the cbostm::Error that `fn` throws, or "(no error)".
#include <cbostm/core/error.hpp>

#include <functional>
#include <string>

namespace cbostm::test {

inline std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const cbostm::Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace cbostm::test
