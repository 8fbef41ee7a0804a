#pragma once
// How a bag message is named in messages, output lines and the semantic map:
// "FILE.bag:/topic@1527240251.981310000" (its header stamp, to the nanosecond).
#include <cbostm/bag/ros_messages.hpp>

#include <string>

namespace cbostm::bag {

[[nodiscard]] std::string message_name(const std::string& bag, const std::string& topic, const MessageHeader& header);

}  // namespace cbostm::bag
