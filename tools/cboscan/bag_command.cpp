// cboscan bag info: what a rosbag holds (topics, types, message counts), to choose --topic.
#include "commands.hpp"

#include <cbostm/bag/bag_frames.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <memory>

namespace cboscan {

void add_bag_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("bag", "Look into ROS 1 bags");
  cmd->require_subcommand(1);
  auto bags = std::make_shared<std::vector<std::string>>();
  CLI::App* info = cmd->add_subcommand("info", "List a bag's topics with their types and message counts");
  info->add_option("bags", *bags, "Bags (.bag)")->required();
  info->callback([bags] {
    for (const auto& path : *bags) {
      const cbostm::BagReader reader(path);
      const auto topics = reader.topics();
      std::size_t name_width = 5;
      for (const auto& t : topics) name_width = std::max(name_width, t.name.size());
      fmt::print("{}\n", path);
      for (const auto& t : topics) fmt::print("  {:<{}}  {:>8}  {}\n", t.name, name_width, t.messages, t.type);
    }
  });
}

}  // namespace cboscan
