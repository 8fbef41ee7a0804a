#pragma once
// One exception type for bad input and runtime failures. Its message already names the file and,
// where known, the line and key, so the CLI prints it as is and exits 1.
#include <stdexcept>
#include <string>
#include <string_view>

namespace cbostm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A message made safe to print as one line: control characters (a newline in a file name, an
// escape sequence) become \n, \r, \t or \xNN; everything else is kept.
[[nodiscard]] std::string one_line(std::string_view message);

}  // namespace cbostm
