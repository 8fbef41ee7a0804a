// Built as C++17 (tests/bag/CMakeLists.txt), as src/bag/ros_bag_file.cpp is.
#include "bag_writer.hpp"

#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>

namespace cbostm::test {
namespace {

ros::Time time_of(const bag::MessageHeader& h) { return ros::Time(h.sec, h.nsec); }
ros::Time record_time(const bag::MessageHeader& h) { return h.sec == 0 && h.nsec == 0 ? ros::Time(1, 0) : time_of(h); }

std_msgs::Header header(const bag::MessageHeader& h) {
  std_msgs::Header out;
  out.frame_id = h.frame_id;
  out.stamp = time_of(h);
  return out;
}

}  // namespace

struct BagWriter::Impl {
  rosbag::Bag bag;
};

BagWriter::BagWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->bag.open(path, rosbag::bagmode::Write);
}

BagWriter::~BagWriter() { impl_->bag.close(); }

void BagWriter::cloud(const std::string& topic, const bag::CloudMessage& c) {
  sensor_msgs::PointCloud2 m;
  m.header = header(c.header);
  m.width = c.width;
  m.height = c.height;
  for (const auto& f : c.fields) {
    sensor_msgs::PointField p;
    p.name = f.name;
    p.offset = f.offset;
    p.datatype = f.datatype;
    p.count = f.count;
    m.fields.push_back(p);
  }
  m.is_bigendian = c.big_endian;
  m.point_step = c.point_step;
  m.row_step = c.row_step;
  m.data = c.data;
  m.is_dense = false;
  impl_->bag.write(topic, record_time(c.header), m);
}

void BagWriter::image(const std::string& topic, const bag::ImageMessage& i) {
  sensor_msgs::Image m;
  m.header = header(i.header);
  m.width = i.width;
  m.height = i.height;
  m.encoding = i.encoding;
  m.is_bigendian = i.big_endian;
  m.step = i.step;
  m.data = i.data;
  impl_->bag.write(topic, record_time(i.header), m);
}

void BagWriter::compressed_image(const std::string& topic, const bag::CompressedImageMessage& c) {
  sensor_msgs::CompressedImage m;
  m.header = header(c.header);
  m.format = c.format;
  m.data = c.data;
  impl_->bag.write(topic, record_time(c.header), m);
}

void BagWriter::camera_info(const std::string& topic, const bag::CameraInfoMessage& c) {
  sensor_msgs::CameraInfo m;
  m.header = header(c.header);
  m.width = c.width;
  m.height = c.height;
  m.distortion_model = "plumb_bob";
  m.D.assign(5, 0.0);
  std::copy(c.K, c.K + 9, m.K.begin());
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {c.K[0], 0, c.K[2], 0, 0, c.K[4], c.K[5], 0, 0, 0, 1, 0};
  impl_->bag.write(topic, record_time(c.header), m);
}

void BagWriter::transform(const std::string& parent, const std::string& child, const Eigen::Isometry3d& T,
                          const bag::MessageHeader& stamp, bool is_static) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = time_of(stamp);
  t.child_frame_id = child;
  t.transform.translation.x = T.translation().x();
  t.transform.translation.y = T.translation().y();
  t.transform.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  tf2_msgs::TFMessage m;
  m.transforms.push_back(t);
  impl_->bag.write(is_static ? "/tf_static" : "/tf", record_time(stamp), m);
}

void BagWriter::text(const std::string& topic, const std::string& text, const bag::MessageHeader& stamp) {
  std_msgs::String m;
  m.data = text;
  impl_->bag.write(topic, record_time(stamp), m);
}

}  // namespace cbostm::test
