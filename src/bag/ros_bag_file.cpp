// Built as C++17 (src/bag/CMakeLists.txt): ROS 1's generated message headers use
// std::allocator<void>::rebind, which C++20 removed.
#include "bag/ros_bag_file.hpp"

#include "bag/bag_record_check.hpp"
#include "bag/serialized_messages.hpp"

#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/core/error.hpp>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>
#include <map>
#include <set>

namespace cbostm {

bool bag_support_built() { return true; }

namespace bag {
namespace {

std::string beyond_tolerance(double tolerance) {
  std::ostringstream out;
  out << "; nor any within the tolerance of " << tolerance << " s";
  return out.str();
}

// The message's serialized bytes into `bytes`; false when its definition is not T's (not decoded).
template <typename T>
bool bytes_of(const rosbag::MessageInstance& m, std::vector<std::uint8_t>& bytes) {
  if (m.getMD5Sum() != ros::message_traits::MD5Sum<T>::value()) return false;
  bytes.resize(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  return true;
}

// tf2 takes frame ids without the leading '/' that ROS 1 bags often carry ("/ground").
std::string tf_frame(std::string id) {
  const auto first = id.find_first_not_of('/');
  return first == std::string::npos ? std::string() : id.substr(first);
}

// The bag's record time, for a message whose header stamp is zero.
MessageHeader record_time_of(const rosbag::MessageInstance& m) {
  MessageHeader out;
  out.sec = m.getTime().sec;
  out.nsec = m.getTime().nsec;
  return out;
}

geometry_msgs::TransformStamped to_ros(const TransformMessage& t) {
  geometry_msgs::TransformStamped out;
  out.header.frame_id = t.header.frame_id;
  out.header.stamp = ros::Time(t.header.sec, t.header.nsec);
  out.child_frame_id = t.child_frame_id;
  auto& p = out.transform.translation;
  auto& q = out.transform.rotation;
  p.x = t.translation[0], p.y = t.translation[1], p.z = t.translation[2];
  q.x = t.rotation[0], q.y = t.rotation[1], q.z = t.rotation[2], q.w = t.rotation[3];
  return out;
}

}  // namespace

struct RosBagFile::Impl {
  std::string path;
  rosbag::Bag bag;
  std::unique_ptr<tf2::BufferCore> tf;
  std::vector<ros::Time> tf_times;  // the stamps of /tf's transforms, sorted, for a lookup with a tolerance

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path + ": not a readable ROS bag: " + what);
  }

  // The whole of /tf and /tf_static, kept for the bag's whole span (tf2 forgets after 10 s by default).
  void load_tf() {
    rosbag::View all(bag);
    const double span = all.size() == 0 ? 0.0 : (all.getEndTime() - all.getBeginTime()).toSec();
    tf = std::make_unique<tf2::BufferCore>(ros::Duration(std::min(span + 10.0, 1e9)));
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
    std::vector<std::uint8_t> bytes;
    for (const rosbag::MessageInstance& m : view) {
      // tf/tfMessage (older bags) has the same definition and MD5 as tf2_msgs/TFMessage.
      if (!bytes_of<tf2_msgs::TFMessage>(m, bytes)) continue;
      std::vector<TransformMessage> transforms;
      bool fit = false;
      try {
        fit = tf_from_serialized(bytes.data(), bytes.size(), transforms);
      } catch (const Error& e) {
        fail(e.what());  // ROS's words: the bytes end before the message
      }
      if (!fit) fail("a message on " + m.getTopic() + " claims more bytes than it holds");
      const bool is_static = m.getTopic() == "/tf_static";
      for (const auto& t : transforms) {
        const geometry_msgs::TransformStamped stamped = to_ros(t);
        (void)tf->setTransform(stamped, "bag", is_static);
        if (!is_static) tf_times.push_back(stamped.header.stamp);
      }
    }
    std::sort(tf_times.begin(), tf_times.end());
    tf_times.erase(std::unique(tf_times.begin(), tf_times.end()), tf_times.end());
  }

  std::optional<Eigen::Isometry3d> transform_at(const std::string& to, const std::string& from, const ros::Time& at,
                                                std::string* why) const {
    if (!tf->canTransform(to, from, at, why)) return std::nullopt;
    const geometry_msgs::TransformStamped t = tf->lookupTransform(to, from, at);
    const auto& q = t.transform.rotation;
    const auto& p = t.transform.translation;
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    out.translation() = Eigen::Vector3d(p.x, p.y, p.z);
    return out;
  }
};

RosBagFile::RosBagFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // rosbag_storage trusts the bag's record framing: checked first (bag_record_check.hpp).
  check_bag_records(path, path);
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
    impl_->load_tf();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    impl_->fail(e.what());
  }
}

RosBagFile::~RosBagFile() = default;

const std::string& RosBagFile::path() const { return impl_->path; }

std::vector<TopicSummary> RosBagFile::topics() const {
  std::map<std::string, TopicSummary> by_name;
  try {
    rosbag::View view(impl_->bag);
    std::map<std::string, std::set<std::string>> types;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      types[c->topic].insert(c->datatype);
      by_name[c->topic].name = c->topic;
    }
    for (auto& [name, t] : by_name) {
      t.types.assign(types[name].begin(), types[name].end());
      t.messages = rosbag::View(impl_->bag, rosbag::TopicQuery(name)).size();
    }
  } catch (const std::exception& e) {
    impl_->fail(e.what());
  }
  std::vector<TopicSummary> out;
  for (auto& [name, t] : by_name) out.push_back(std::move(t));
  return out;
}

void RosBagFile::for_each(const std::string& topic, std::uint64_t max_bytes,
                          const std::function<bool(RawMessage&&)>& visit) const {
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  try {
    view = std::make_unique<rosbag::View>(impl_->bag, rosbag::TopicQuery(topic));
    it = view->begin();
  } catch (const std::exception& e) {
    impl_->fail(e.what());
  }
  std::vector<std::uint8_t> bytes;
  for (;;) {
    RawMessage out;
    // Only the bag's own work is in the try: an exception of `visit` is the caller's.
    try {
      if (it == view->end()) return;
      const rosbag::MessageInstance& m = *it;
      out.type = m.getDataType();
      out.record_time = m.getTime().toSec();
      out.bytes = m.size();
      out.too_big = out.bytes > max_bytes;
      if (out.too_big) {
        // Not decoded: refused by the caller.
      } else if (out.type == "sensor_msgs/PointCloud2") {
        if (bytes_of<sensor_msgs::PointCloud2>(m, bytes)) {
          out.lengths_fit = cloud_from_serialized(bytes.data(), bytes.size(), record_time_of(m), out.cloud);
          if (out.lengths_fit) out.kind = RawMessage::Kind::cloud;
        }
      } else if (out.type == "sensor_msgs/Image") {
        if (bytes_of<sensor_msgs::Image>(m, bytes)) {
          out.lengths_fit = image_from_serialized(bytes.data(), bytes.size(), record_time_of(m), out.image);
          if (out.lengths_fit) out.kind = RawMessage::Kind::image;
        }
      } else if (out.type == "sensor_msgs/CompressedImage") {
        if (bytes_of<sensor_msgs::CompressedImage>(m, bytes)) {
          out.lengths_fit = compressed_from_serialized(bytes.data(), bytes.size(), record_time_of(m), out.compressed);
          if (out.lengths_fit) out.kind = RawMessage::Kind::compressed;
        }
      }
    } catch (const std::exception& e) {
      impl_->fail(e.what());
    }
    if (!visit(std::move(out))) return;
    try {
      ++it;
    } catch (const std::exception& e) {
      impl_->fail(e.what());
    }
  }
}

std::vector<CameraInfoMessage> RosBagFile::camera_infos(const std::string& topic) const {
  std::vector<CameraInfoMessage> out;
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    std::vector<std::uint8_t> bytes;
    for (const rosbag::MessageInstance& m : view) {
      if (m.size() > (1u << 20) || !bytes_of<sensor_msgs::CameraInfo>(m, bytes)) continue;
      CameraInfoMessage info;
      if (camera_info_from_serialized(bytes.data(), bytes.size(), record_time_of(m), info)) out.push_back(std::move(info));
    }
  } catch (const std::exception& e) {
    impl_->fail(e.what());
  }
  return out;
}

std::optional<Eigen::Isometry3d> RosBagFile::lookup(const std::string& target, const std::string& source,
                                                    const MessageHeader& stamp, double tolerance, double& offset,
                                                    std::string& why) const {
  offset = 0.0;
  const std::string to = tf_frame(target);
  const std::string from = tf_frame(source);
  if (to.empty() || from.empty()) {
    why = "an empty frame id";
    return std::nullopt;
  }
  if (to == from) return Eigen::Isometry3d::Identity();
  try {
    const ros::Time at(stamp.sec, stamp.nsec);
    if (auto exact = impl_->transform_at(to, from, at, &why)) return exact;
    if (!(tolerance > 0.0)) return std::nullopt;
    // The /tf stamps nearest the message's first, outwards on both sides, within the tolerance.
    const auto& times = impl_->tf_times;
    auto after = std::lower_bound(times.begin(), times.end(), at);
    auto before = std::make_reverse_iterator(after);
    for (int tries = 0; tries < 1000; ++tries) {
      const double gap_after = after == times.end() ? std::numeric_limits<double>::infinity() : (*after - at).toSec();
      const double gap_before = before == times.rend() ? std::numeric_limits<double>::infinity() : (at - *before).toSec();
      if (std::min(gap_after, gap_before) > tolerance) break;
      const ros::Time candidate = gap_after <= gap_before ? *after++ : *before++;
      if (auto near = impl_->transform_at(to, from, candidate, nullptr)) {
        offset = (candidate - at).toSec();
        return near;
      }
    }
    why += beyond_tolerance(tolerance);
    return std::nullopt;
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace bag
}  // namespace cbostm
