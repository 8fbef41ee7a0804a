#pragma once
// Helpers of the tests that run the built cboscan and read the pose errors of its metrics.json.
#include "eval_test_util.hpp"

#include <cmath>
#include <cstdlib>
#include <regex>
#include <string>
#include <sys/wait.h>

namespace cbostm::evaltest {

// Runs `cboscan ARGS` with stdout and stderr into DIR/stdout.txt and DIR/stderr.txt; its exit status.
inline int run(const std::string& args, const ScratchDir& dir) {
  const std::string cmd = std::string("'") + CBOSTM_CBOSCAN + "' " + args + " >'" + (dir / "stdout.txt").string() +
                          "' 2>'" + (dir / "stderr.txt").string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The object "pose_error" of `model` in metrics.json (written by our JsonWriter, no spaces).
inline std::string pose_error_of(const std::string& json, const std::string& model) {
  const std::size_t at = json.find("\"" + model + "\":{\"labels\"");
  if (at == std::string::npos) return {};
  const std::size_t pe = json.find("\"pose_error\":", at);
  const std::size_t next_model = json.find(":{\"labels\"", at + model.size() + 12);
  if (pe == std::string::npos || (next_model != std::string::npos && pe > next_model)) return {};
  return json.substr(pe, json.find("}}", pe) + 2 - pe);
}

inline double number_after(const std::string& text, const std::string& stat, const std::string& field) {
  const std::regex re("\"" + stat + "\":\\{\"count\":[0-9]+,\"median\":([^,]+),\"p95\":([^,]+),\"max\":([^}]+)\\}");
  std::smatch m;
  if (!std::regex_search(text, m, re)) return std::nan("");
  const int group = field == "median" ? 1 : field == "p95" ? 2 : 3;
  const std::string v = m[group].str();
  return v == "null" ? std::nan("") : std::stod(v);
}

}  // namespace cbostm::evaltest
