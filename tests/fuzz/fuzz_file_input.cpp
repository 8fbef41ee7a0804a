#include "fuzz_input.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace cbostm::fuzz {
namespace {

// One file per process and format, rewritten for every input; in /dev/shm when there is one, so
// the fuzzer does not wear a disk.
std::filesystem::path scratch_file(const std::string& format) {
  const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm")
                                                                               : std::filesystem::temp_directory_path();
  const char* ext = format == "predictions" ? ".csv" : ".yaml";
  return dir / ("cbostm_fuzz_" + std::to_string(::getpid()) + "_" + format + ext);
}

// The scratch file, removed when the process ends.
struct ScratchFile {
  std::filesystem::path path;
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

}  // namespace

void read_file_input(std::string_view bytes, const std::string& format) {
  static const ScratchFile scratch{scratch_file(format)};
  const std::filesystem::path& path = scratch.path;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      std::abort();
    }
  }
  try {
    if (format == "site") {
      (void)load_site(path);
    } else if (format == "template") {
      (void)read_template_file(path);
    } else {
      (void)read_predictions_csv(path);
    }
  } catch (const Error&) {
    // A clean refusal is a correct answer.
  }
}

}  // namespace cbostm::fuzz
