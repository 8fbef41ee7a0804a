// Replays corpus files through the readers: replay_corpus FORMAT DIR [DIR...] [FORMAT DIR...],
// FORMAT one of pcd ply png tiff pgm site template predictions bag bag_messages (this one with ROS only).
// Every file must give a frame or a cbostm::Error; a crash or any other exception fails the run.
// Prints each file's name before reading it, so a crash names the file that caused it.
#include "fuzz_input.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::string format;
  std::size_t total = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (cbostm::fuzz::is_frame_format(arg) || arg == "site" || arg == "template" || arg == "predictions" || arg == "bag" ||
        arg == "bag_messages") {
      format = arg;
      continue;
    }
    if (format.empty() || !fs::is_directory(arg)) {
      std::fprintf(stderr, "usage: replay_corpus FORMAT DIR [DIR...] ... (%s is not a directory)\n", arg.c_str());
      return 2;
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(arg)) {
      if (e.is_regular_file() && e.path().filename().string() != "README.md") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& p : files) {
      std::ifstream in(p, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      // Named before it is read, so that a crash shows which file caused it.
      std::printf("  %s\n", p.filename().string().c_str());
      std::fflush(stdout);
      try {
        if (format == "bag") {
          cbostm::fuzz::read_bag_input(bytes);
        } else if (format == "bag_messages") {
#if CBOSTM_FUZZ_BAG_MESSAGES
          cbostm::fuzz::read_bag_message_input(bytes);
#else
          std::fprintf(stderr, "bag_messages: built without ROS\n");
          return 2;
#endif
        } else if (cbostm::fuzz::is_frame_format(format)) {
          cbostm::fuzz::read_frame_input(bytes, format);
        } else {
          cbostm::fuzz::read_file_input(bytes, format);
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: not a cbostm::Error: %s\n", p.string().c_str(), e.what());
        return 1;
      }
    }
    std::printf("%s %s: %zu files, no crash\n", format.c_str(), arg.c_str(), files.size());
    total += files.size();
  }
  std::printf("%zu files replayed\n", total);
  return total > 0 ? 0 : 1;
}
