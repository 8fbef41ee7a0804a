#pragma once
// Runs a shell command and captures its exit status, stdout and stderr (for CLI tests).
#include <string>

namespace cbostm::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

[[nodiscard]] CommandResult run_command(const std::string& command);

}  // namespace cbostm::test
