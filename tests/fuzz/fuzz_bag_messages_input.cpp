// fuzz_bag_messages: cbostm's own bag code over bytes in memory, no rosbag_storage in the loop (a
// rosbag::Bag per input runs at ~63/s; this at thousands). The first byte picks the reader, the
// rest is its input: a whole bag for the record framing check, else one message's serialized bytes
// through serialized_messages.hpp (serialized_lengths_fit, then ROS's deserializer) and on through
// the decoders that make frames of it (message_frames.hpp), as the bag reader does.
#include "fuzz_input.hpp"

#include "bag/bag_record_check.hpp"
#include "bag/serialized_messages.hpp"

#include <cbostm/bag/message_frames.hpp>
#include <cbostm/core/error.hpp>

#include <vector>

namespace cbostm::fuzz {
namespace {

// A CameraInfo of the image's size with fixed, usable intrinsics, for the Image readers (the bag
// reader takes the topic's own; selector camera_info fuzzes that one).
bag::CameraInfoMessage info_for(const bag::ImageMessage& image) {
  bag::CameraInfoMessage info;
  info.width = image.width;
  info.height = image.height;
  info.K[0] = info.K[4] = 525.0;
  info.K[2] = image.width / 2.0;
  info.K[5] = image.height / 2.0;
  info.K[8] = 1.0;
  return info;
}

void image_frame(const bag::ImageMessage& image) {
  check_frame(bag::image_to_frame(image, info_for(image), "/camera_info", "input", fuzz_limits()));
}

// A CameraInfo from the input with a 16UC1 image of its size (up to 64 x 64; else a 2 x 2 one, which
// its size then does not fit), so that its intrinsics reach depth_to_frame.
void camera_info_frame(const bag::CameraInfoMessage& info) {
  bag::ImageMessage image;
  image.encoding = "16UC1";
  const bool small = info.width <= 64 && info.height <= 64;
  image.width = small ? info.width : 2;
  image.height = small ? info.height : 2;
  image.step = image.width * 2;
  image.data.assign(std::size_t{image.step} * image.height, 0x10);
  check_frame(bag::image_to_frame(image, info, "/camera_info", "input", fuzz_limits()));
}

}  // namespace

void read_bag_message_input(std::string_view bytes) {
  if (bytes.empty()) return;
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data()) + 1;
  const std::size_t size = bytes.size() - 1;
  const bag::MessageHeader record{"", 1527240251, 981310000};  // a record time, for a zero stamp
  try {
    switch (static_cast<BagMessageReader>(static_cast<std::uint8_t>(bytes[0]) % kBagMessageReaders)) {
      case BagMessageReader::records:
        bag::check_bag_record_bytes(data, size, "input.bag");
        break;
      case BagMessageReader::point_cloud2: {
        bag::CloudMessage cloud;
        if (bag::cloud_from_serialized(data, size, record, cloud))
          check_frame(bag::cloud_to_frame(cloud, "input", fuzz_limits()));
        break;
      }
      case BagMessageReader::image: {
        bag::ImageMessage image;
        if (bag::image_from_serialized(data, size, record, image)) image_frame(image);
        break;
      }
      case BagMessageReader::compressed_image: {
        bag::CompressedImageMessage compressed;
        if (bag::compressed_from_serialized(data, size, record, compressed))
          image_frame(bag::decode_compressed_depth(compressed, "input", fuzz_limits()));
        break;
      }
      case BagMessageReader::camera_info: {
        bag::CameraInfoMessage info;
        if (bag::camera_info_from_serialized(data, size, record, info)) camera_info_frame(info);
        break;
      }
      case BagMessageReader::tf_message: {
        std::vector<bag::TransformMessage> transforms;
        (void)bag::tf_from_serialized(data, size, transforms);
        break;
      }
    }
  } catch (const Error&) {
    // A clean refusal is a correct answer.
  }
}

}  // namespace cbostm::fuzz
