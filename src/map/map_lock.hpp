#pragma once
// One writer per semantic map: an exclusive flock(2) on MAP.lock, held while the object lives and
// released by the kernel when the process ends however it ends (so a SIGKILLed patrol never leaves
// a stale lock). The file names the holder (pid, host, since when) for the message a second
// writer gets. The file itself stays; removing it would race with a writer about to lock it.
#include <filesystem>

namespace cbostm::map_detail {

class WriterLock {
 public:
  // Throws cbostm::Error naming the map and the holder when another process writes it.
  explicit WriterLock(const std::filesystem::path& map);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace cbostm::map_detail
