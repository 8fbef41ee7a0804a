#pragma once
// Runs one of PCL's file readers into a PCLPointCloud2 and turns each way it can fail (an
// exception, a non-zero return) into one cbostm::Error. PCL's console is silenced first.
#include <cbostm/core/error.hpp>

#include "io/pcl_quiet.hpp"

#include <fmt/core.h>
#include <pcl/PCLPointCloud2.h>

#include <exception>
#include <string>

namespace cbostm::io {

// `failed`: the message when PCL throws (its reason is appended); `refused`: when it returns an error.
template <typename Reader>
[[nodiscard]] pcl::PCLPointCloud2 read_with_pcl(const std::string& name, const std::string& failed,
                                                const std::string& refused) {
  silence_pcl_console();
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int rc = -1;
  try {
    rc = Reader().read(name, cloud, origin, orientation, version);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: {}: {}", name, failed, e.what()));
  } catch (...) {
    throw Error(fmt::format("{}: {}", name, failed));
  }
  if (rc != 0) throw Error(fmt::format("{}: {}", name, refused));
  return cloud;
}

}  // namespace cbostm::io
