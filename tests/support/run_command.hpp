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

// Starts `command` in /bin/sh without waiting for it (for tests that kill it); returns its pid,
// which is the command's own (exec), or -1.
[[nodiscard]] int spawn(const std::string& command);

}  // namespace cbostm::test
