#pragma once
// One exception type for bad input and runtime failures. Its message already names the file and,
// where known, the line and key, so the CLI prints it as is and exits 1.
#include <stdexcept>
#include <string>

namespace cbostm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cbostm
