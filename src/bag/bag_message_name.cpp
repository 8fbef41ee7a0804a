#include "bag/bag_message_name.hpp"

#include <fmt/core.h>

namespace cbostm::bag {

std::string message_name(const std::string& bag, const std::string& topic, const MessageHeader& header) {
  return fmt::format("{}:{}@{}.{:09d}", bag, topic, header.sec, header.nsec);
}

}  // namespace cbostm::bag
