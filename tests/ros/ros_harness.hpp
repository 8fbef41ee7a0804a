#pragma once
// The ROS side of the node test, in a translation unit of its own (C++17, as ROS 1's headers need;
// the test is C++20, as cbostm's need): writing a bag of clouds and TF, and listening to a topic
// of strings. Standard library and Eigen only here.
#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace cbostm::test::ros_harness {

struct Cloud {
  std::vector<Eigen::Vector3f> points;  // organised, row-major
  std::uint32_t width = 0, height = 1;
  double stamp = 0;
  std::string frame_id;
  bool with_z = true;  // false: a malformed cloud with fields x and y only
};

struct Transform {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // child in parent
  std::string parent, child;
  double stamp = 0;
};

// A depth image as a driver publishes it: one u16 per pixel (16UC1: millimetres), row-major.
struct DepthImage {
  std::vector<std::uint16_t> depth;
  std::uint32_t width = 0, height = 0;
  double stamp = 0;
  std::string frame_id;
  std::string encoding = "16UC1";  // written as given, so a test can publish a wrong one
};

// A sensor_msgs/CompressedImage as compressed_depth_image_transport sends it: a 12-byte header,
// then a 16-bit PNG.
struct CompressedDepth {
  std::vector<std::uint8_t> data;
  double stamp = 0;
  std::string frame_id;
  std::string format = "16UC1; compressedDepth png";
};

struct CameraInfo {
  std::uint32_t width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// One step of the bag: one message of transforms on /tf, then the clouds and the images, plain or
// compressed (each with a CameraInfo of the same stamp).
struct BagStep {
  std::vector<Transform> tf;
  std::vector<Cloud> clouds;
  std::vector<DepthImage> images;
  std::vector<CompressedDepth> compressed;
};

struct BagTopics {
  std::string points, image, camera_info, compressed;
};

// A bag as a robot records it: `fixed` latched on /tf_static, then the steps `spacing` seconds of
// bag time apart (the stamps are the messages' own). Clouds as an Astra driver publishes them: x y
// z float32 and 4 bytes of padding per point.
void write_bag(const std::filesystem::path& path, const BagTopics& topics, const Transform& fixed,
               const std::vector<BagStep>& steps, double spacing, const CameraInfo& camera = {});

// This process as a ROS node (master at ROS_MASTER_URI) listening to a std_msgs/String topic.
class StringListener {
 public:
  // Waits up to `master_timeout` seconds for the master; throws std::runtime_error without one.
  StringListener(const std::string& topic, double master_timeout);
  ~StringListener();
  StringListener(const StringListener&) = delete;
  StringListener& operator=(const StringListener&) = delete;

  [[nodiscard]] bool has_publisher() const;
  [[nodiscard]] std::vector<std::string> received() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbostm::test::ros_harness
