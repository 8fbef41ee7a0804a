#include "ros_harness.hpp"

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace cbostm::test::ros_harness {
namespace {

geometry_msgs::TransformStamped message_of(const Transform& t) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = ros::Time(t.stamp);
  m.header.frame_id = t.parent;
  m.child_frame_id = t.child;
  m.transform.translation.x = t.T.translation().x();
  m.transform.translation.y = t.T.translation().y();
  m.transform.translation.z = t.T.translation().z();
  const Eigen::Quaterniond r(t.T.linear());
  m.transform.rotation.w = r.w();
  m.transform.rotation.x = r.x();
  m.transform.rotation.y = r.y();
  m.transform.rotation.z = r.z();
  return m;
}

sensor_msgs::PointCloud2 message_of(const Cloud& f) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = ros::Time(f.stamp);
  c.header.frame_id = f.frame_id;
  c.width = f.width;
  c.height = f.height;
  for (const char* name : {"x", "y", "z"}) {
    if (!f.with_z && std::string(name) == "z") break;
    sensor_msgs::PointField field;
    field.name = name;
    field.offset = static_cast<std::uint32_t>(4 * c.fields.size());
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    c.fields.push_back(field);
  }
  c.point_step = 16;
  c.row_step = c.point_step * c.width;
  c.is_dense = false;
  c.data.assign(static_cast<std::size_t>(c.row_step) * c.height, 0);
  for (std::size_t i = 0; i < f.points.size(); ++i) std::memcpy(&c.data[i * c.point_step], f.points[i].data(), 12);
  return c;
}

sensor_msgs::Image message_of(const DepthImage& d) {
  sensor_msgs::Image m;
  m.header.stamp = ros::Time(d.stamp);
  m.header.frame_id = d.frame_id;
  m.width = d.width;
  m.height = d.height;
  m.encoding = d.encoding;
  m.is_bigendian = 0;
  m.step = 2 * d.width;
  m.data.resize(d.depth.size() * 2);
  std::memcpy(m.data.data(), d.depth.data(), m.data.size());
  return m;
}

sensor_msgs::CompressedImage message_of(const CompressedDepth& d) {
  sensor_msgs::CompressedImage m;
  m.header.stamp = ros::Time(d.stamp);
  m.header.frame_id = d.frame_id;
  m.format = d.format;
  m.data = d.data;
  return m;
}

sensor_msgs::CameraInfo message_of(const CameraInfo& c, double stamp, const std::string& frame_id) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = ros::Time(stamp);
  m.header.frame_id = frame_id;
  m.width = c.width;
  m.height = c.height;
  m.distortion_model = "plumb_bob";
  m.D.assign(5, 0.0);
  m.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  return m;
}

template <class M>
boost::shared_ptr<ros::M_string> latched(const std::string& topic) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["topic"] = topic;
  (*h)["type"] = ros::message_traits::datatype<M>();
  (*h)["md5sum"] = ros::message_traits::md5sum<M>();
  (*h)["message_definition"] = ros::message_traits::definition<M>();
  (*h)["callerid"] = "/cbostm_test";
  (*h)["latching"] = "1";
  return h;
}

}  // namespace

void write_bag(const std::filesystem::path& path, const BagTopics& topics, const Transform& fixed,
               const std::vector<BagStep>& steps, double spacing, const CameraInfo& camera) {
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  ros::Time t(100, 0);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(message_of(fixed));
  bag.write("/tf_static", t, statics, latched<tf2_msgs::TFMessage>("/tf_static"));
  for (const BagStep& step : steps) {
    t += ros::Duration(spacing);
    tf2_msgs::TFMessage tf;
    for (const Transform& x : step.tf) tf.transforms.push_back(message_of(x));
    bag.write("/tf", t, tf);
    ros::Time at = t;
    for (const Cloud& c : step.clouds) {
      at += ros::Duration(spacing / 10);
      bag.write(topics.points, at, message_of(c));
    }
    for (const DepthImage& d : step.images) {
      at += ros::Duration(spacing / 10);
      bag.write(topics.camera_info, at, message_of(camera, d.stamp, d.frame_id));
      bag.write(topics.image, at + ros::Duration(spacing / 20), message_of(d));
    }
    for (const CompressedDepth& d : step.compressed) {
      at += ros::Duration(spacing / 10);
      bag.write(topics.camera_info, at, message_of(camera, d.stamp, d.frame_id));
      bag.write(topics.compressed, at + ros::Duration(spacing / 20), message_of(d));
    }
  }
  bag.close();
}

struct StringListener::Impl {
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Subscriber sub;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  mutable std::mutex m;
  std::vector<std::string> received;
};

StringListener::StringListener(const std::string& topic, double master_timeout) : impl_(std::make_unique<Impl>()) {
  ros::init(ros::M_string{}, "cbostm_test", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(master_timeout);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() > until) throw std::runtime_error("no ROS master at " + ros::master::getURI());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  impl_->nh = std::make_unique<ros::NodeHandle>();
  Impl* impl = impl_.get();
  impl_->sub = impl_->nh->subscribe<std_msgs::String>(topic, 1000, [impl](const std_msgs::String::ConstPtr& s) {
    const std::lock_guard<std::mutex> lock(impl->m);
    impl->received.push_back(s->data);
  });
  impl_->spinner = std::make_unique<ros::AsyncSpinner>(1);
  impl_->spinner->start();
}

StringListener::~StringListener() {
  impl_->spinner->stop();
  impl_->sub.shutdown();
  impl_->nh.reset();
  ros::shutdown();
}

bool StringListener::has_publisher() const { return impl_->sub.getNumPublishers() > 0; }

std::vector<std::string> StringListener::received() const {
  const std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->received;
}

}  // namespace cbostm::test::ros_harness
