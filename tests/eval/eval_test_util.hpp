#pragma once
// Helpers for the eval tests: predictions expanded from a confusion matrix, a scratch folder.
#include <cbostm/eval/metrics.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace cbostm::evaltest {

// matrix[truth][predicted] counts become that many predictions, row by row.
inline void add_confusion(std::vector<Prediction>& out, const std::string& model,
                          const std::vector<std::string>& labels,
                          const std::vector<std::vector<int>>& matrix) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (std::size_t j = 0; j < labels.size(); ++j) {
      for (int n = 0; n < matrix[i][j]; ++n) {
        Prediction p;
        p.file = model + "_" + std::to_string(out.size()) + ".pcd";
        p.object = model + "_1";
        p.model = model;
        p.truth = labels[i];
        p.predicted = labels[j];
        out.push_back(p);
      }
    }
  }
}

class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("cbostm-eval-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // Bytes as given (binary), so CRLF and BOM tests see exactly what they wrote.
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cbostm::evaltest
