#pragma once
// PCL prints its own warnings and errors to the console; our reader reports one clear
// cbostm::Error instead, so PCL's output is switched off (once, process-wide) before it is used.

namespace cbostm::io {

void silence_pcl_console();

}  // namespace cbostm::io
