// Built as C++17 (src/bag/CMakeLists.txt): ROS 1's generated message headers use
// std::allocator<void>::rebind, which C++20 removed.
#include "bag/ros_bag_file.hpp"

#include "bag/bag_record_check.hpp"
#include "bag/serialized_lengths.hpp"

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

// The message's serialized bytes hold every length they claim (serialized_lengths.hpp).
bool lengths_fit(const rosbag::MessageInstance& m, SerializedType type) {
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  return serialized_lengths_fit(bytes.data(), bytes.size(), type);
}

// The message as T when its definition is T's and its lengths fit its bytes; else null.
template <typename T>
boost::shared_ptr<T> decode(const rosbag::MessageInstance& m, SerializedType type, bool& lengths_ok) {
  if (m.getMD5Sum() != ros::message_traits::MD5Sum<T>::value()) return nullptr;
  lengths_ok = lengths_fit(m, type);
  return lengths_ok ? m.instantiate<T>() : nullptr;
}

// tf2 takes frame ids without the leading '/' that ROS 1 bags often carry ("/ground").
std::string tf_frame(std::string id) {
  const auto first = id.find_first_not_of('/');
  return first == std::string::npos ? std::string() : id.substr(first);
}

MessageHeader header_of(const std_msgs::Header& h, const ros::Time& record_time) {
  MessageHeader out;
  out.frame_id = h.frame_id;
  const ros::Time& t = h.stamp.isZero() ? record_time : h.stamp;
  out.sec = t.sec;
  out.nsec = t.nsec;
  return out;
}

void copy(const sensor_msgs::PointCloud2& m, CloudMessage& out) {
  out.width = m.width;
  out.height = m.height;
  out.big_endian = m.is_bigendian != 0;
  out.point_step = m.point_step;
  out.row_step = m.row_step;
  for (const auto& f : m.fields) out.fields.push_back({f.name, f.offset, f.datatype, f.count});
  out.data = m.data;
}

void copy(const sensor_msgs::Image& m, ImageMessage& out) {
  out.width = m.width;
  out.height = m.height;
  out.encoding = m.encoding;
  out.big_endian = m.is_bigendian != 0;
  out.step = m.step;
  out.data = m.data;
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
    for (const rosbag::MessageInstance& m : view) {
      // tf/tfMessage (older bags) has the same definition and MD5 as tf2_msgs/TFMessage.
      bool lengths_ok = true;
      const auto msg = decode<tf2_msgs::TFMessage>(m, SerializedType::tf_message, lengths_ok);
      if (!lengths_ok) fail("a message on " + m.getTopic() + " claims more bytes than it holds");
      if (!msg) continue;
      const bool is_static = m.getTopic() == "/tf_static";
      for (const auto& t : msg->transforms) {
        (void)tf->setTransform(t, "bag", is_static);
        if (!is_static) tf_times.push_back(t.header.stamp);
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
        if (const auto msg = decode<sensor_msgs::PointCloud2>(m, SerializedType::point_cloud2, out.lengths_fit)) {
          out.kind = RawMessage::Kind::cloud;
          out.cloud.header = header_of(msg->header, m.getTime());
          copy(*msg, out.cloud);
        }
      } else if (out.type == "sensor_msgs/Image") {
        if (const auto msg = decode<sensor_msgs::Image>(m, SerializedType::image, out.lengths_fit)) {
          out.kind = RawMessage::Kind::image;
          out.image.header = header_of(msg->header, m.getTime());
          copy(*msg, out.image);
        }
      } else if (out.type == "sensor_msgs/CompressedImage") {
        if (const auto msg = decode<sensor_msgs::CompressedImage>(m, SerializedType::compressed_image, out.lengths_fit)) {
          out.kind = RawMessage::Kind::compressed;
          out.compressed.header = header_of(msg->header, m.getTime());
          out.compressed.format = msg->format;
          out.compressed.data = msg->data;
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
    for (const rosbag::MessageInstance& m : view) {
      bool lengths_ok = true;
      const auto msg = m.size() > (1u << 20) ? nullptr : decode<sensor_msgs::CameraInfo>(m, SerializedType::camera_info, lengths_ok);
      if (!msg) continue;
      CameraInfoMessage info;
      info.header = header_of(msg->header, m.getTime());
      info.width = msg->width;
      info.height = msg->height;
      std::copy(msg->K.begin(), msg->K.end(), info.K);
      out.push_back(std::move(info));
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
