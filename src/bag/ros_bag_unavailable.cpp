// RosBagFile when cbostm was configured without ROS (CBOSTM_WITH_ROS=OFF): it says so and does nothing else.
#include "bag/ros_bag_file.hpp"

#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/core/error.hpp>

namespace cbostm {

bool bag_support_built() { return false; }

namespace bag {

struct RosBagFile::Impl {
  std::string path;
};

RosBagFile::RosBagFile(const std::string& path) {
  throw Error(path + ": this cbostm was built without rosbag support (install Debian's ROS 1 packages, e.g. with "
                     "tools/install-deps.sh, and configure with -DCBOSTM_WITH_ROS=ON; docs/building.md)");
}
RosBagFile::~RosBagFile() = default;
const std::string& RosBagFile::path() const { return impl_->path; }
std::vector<TopicSummary> RosBagFile::topics() const { return {}; }
void RosBagFile::for_each(const std::string&, std::uint64_t, const std::function<bool(RawMessage&&)>&) const {}
std::vector<CameraInfoMessage> RosBagFile::camera_infos(const std::string&) const { return {}; }
std::optional<Eigen::Isometry3d> RosBagFile::lookup(const std::string&, const std::string&, const MessageHeader&,
                                                    double, double& offset, std::string& why) const {
  offset = 0.0;
  why = "no rosbag support";
  return std::nullopt;
}

}  // namespace bag
}  // namespace cbostm
