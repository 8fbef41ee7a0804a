#include "io/pcl_quiet.hpp"

#include <pcl/console/print.h>

#include <mutex>

namespace cbostm::io {

void silence_pcl_console() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

}  // namespace cbostm::io
