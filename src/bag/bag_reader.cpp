#include <cbostm/bag/bag_frames.hpp>

#include <cbostm/core/error.hpp>

#include "bag/bag_message_name.hpp"
#include <cbostm/bag/message_frames.hpp>
#include "bag/ros_bag_file.hpp"
#include "io/message_text.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cbostm {
namespace {

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";

std::string joined_types(const bag::TopicSummary& t) {
  std::string out;
  for (const auto& type : t.types) out += (out.empty() ? "" : "|") + type;
  return out;
}

std::string topic_list(const std::vector<bag::TopicSummary>& topics) {
  std::string out;
  for (const auto& t : topics)
    out += fmt::format("{}{} ({}, {} messages)", out.empty() ? "" : ", ", io::display_name(t.name), joined_types(t),
                       t.messages);
  return out.empty() ? "none" : out;
}

// The namespace of a topic: /camera/depth of /camera/depth/image_raw.
std::string namespace_of(const std::string& topic) {
  const auto slash = topic.rfind('/');
  return slash == std::string::npos ? std::string() : topic.substr(0, slash);
}

// <namespace>/camera_info beside /ns/image_raw, as the camera drivers name it; image_transport's
// compressed topics are one level down (/ns/image_raw/compressedDepth).
std::string camera_info_beside(const std::string& image_topic, bool compressed) {
  return namespace_of(compressed ? namespace_of(image_topic) : image_topic) + "/camera_info";
}

// The CameraInfo nearest the image in time (drivers publish one per image, at its stamp).
const bag::CameraInfoMessage& nearest(const std::vector<bag::CameraInfoMessage>& infos, double stamp) {
  return *std::min_element(infos.begin(), infos.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.header.stamp() - stamp) < std::abs(b.header.stamp() - stamp);
  });
}

}  // namespace

struct BagReader::Impl {
  std::filesystem::path path;
  bag::RosBagFile file;
  explicit Impl(const std::filesystem::path& p) : path(p), file(p.string()) {}
};

BagReader::BagReader(const std::filesystem::path& bag) {
  std::error_code ec;
  if (!std::filesystem::exists(bag, ec)) throw Error(fmt::format("{}: no such file", io::display_name(bag.string())));
  if (!std::filesystem::is_regular_file(bag, ec))
    throw Error(fmt::format("{}: not a regular file", io::display_name(bag.string())));
  impl_ = std::make_unique<Impl>(bag);
}

BagReader::~BagReader() = default;
BagReader::BagReader(BagReader&&) noexcept = default;
BagReader& BagReader::operator=(BagReader&&) noexcept = default;

const std::filesystem::path& BagReader::path() const { return impl_->path; }

std::vector<BagTopic> BagReader::topics() const {
  std::vector<BagTopic> out;
  for (const auto& t : impl_->file.topics()) out.push_back({t.name, joined_types(t), t.messages});
  return out;
}

void BagReader::read(const BagReadOptions& options, const std::function<bool(BagMessage&&)>& on_message) const {
  const std::string bag_name = io::display_name(impl_->path.string());
  const auto topics = impl_->file.topics();
  const auto topic = std::find_if(topics.begin(), topics.end(), [&](const auto& t) { return t.name == options.topic; });
  if (topic == topics.end())
    throw Error(fmt::format("{}: no topic {} in this bag (topics: {})", bag_name, io::quote_value(options.topic),
                            topic_list(topics)));
  const auto has_type = [&](const char* type) {
    return std::find(topic->types.begin(), topic->types.end(), type) != topic->types.end();
  };
  if (!has_type(kCloudType) && !has_type(kImageType) && !has_type(kCompressedType))
    throw Error(fmt::format("{}: topic {} is {}; frames are read from {}, {} (depth) or {} (compressedDepth) topics",
                            bag_name, io::display_name(options.topic), joined_types(*topic), kCloudType, kImageType,
                            kCompressedType));

  std::vector<bag::CameraInfoMessage> infos;
  const bool compressed = has_type(kCompressedType);
  const std::string info_topic = options.camera_info_topic.empty() ? camera_info_beside(options.topic, compressed)
                                                                   : options.camera_info_topic;
  if (has_type(kImageType) || compressed) {
    infos = impl_->file.camera_infos(info_topic);
    if (infos.empty())
      throw Error(fmt::format("{}: no sensor_msgs/CameraInfo on {} for the depth images of {} (name the topic that has "
                              "them with --camera-info-topic)",
                              bag_name, io::display_name(info_topic), io::display_name(options.topic)));
  }

  // The serialized message may be a little larger than its pixels or points; the decoders check those.
  const std::uint64_t max_bytes = options.limits.max_data_bytes + (1u << 20);
  impl_->file.for_each(options.topic, max_bytes, [&](bag::RawMessage&& raw) {
    using Kind = bag::RawMessage::Kind;
    const bag::MessageHeader& header = raw.kind == Kind::cloud        ? raw.cloud.header
                                       : raw.kind == Kind::compressed ? raw.compressed.header
                                                                      : raw.image.header;
    BagMessage out;
    if (raw.kind == Kind::other) {
      // Not decoded: name it by the time the bag recorded it.
      bag::MessageHeader at;
      at.sec = static_cast<std::uint32_t>(raw.record_time);
      at.nsec = static_cast<std::uint32_t>(std::llround((raw.record_time - at.sec) * 1e9) % 1000000000);
      out.name = bag::message_name(bag_name, options.topic, at);
      out.stamp = raw.record_time;
      out.refusal = raw.too_big ? fmt::format("{}: a message of {} bytes, beyond the limit of {} bytes of data (raise "
                                              "ReadLimits::max_data_bytes or CBOSTM_READ_MAX_DATA_BYTES)",
                                              out.name, raw.bytes, options.limits.max_data_bytes)
                    : !raw.lengths_fit
                        ? fmt::format("{}: a {} message whose strings or arrays claim more bytes than it holds",
                                      out.name, io::display_name(raw.type))
                        : fmt::format("{}: a {} message that does not decode as one (its definition differs)",
                                      out.name, io::display_name(raw.type));
      return on_message(std::move(out));
    }
    out.name = bag::message_name(bag_name, options.topic, header);
    out.stamp = header.stamp();
    try {
      if (raw.kind == Kind::compressed) raw.image = bag::decode_compressed_depth(raw.compressed, out.name, options.limits);
      Frame frame = raw.kind == Kind::cloud ? bag::cloud_to_frame(raw.cloud, out.name, options.limits)
                                            : bag::image_to_frame(raw.image, nearest(infos, out.stamp), info_topic,
                                                                  out.name, options.limits);
      std::string why;
      if (header.frame_id.empty()) {
        out.refusal = fmt::format("{}: the message header has no frame_id, so its sensor pose is unknown", out.name);
      } else if (const auto W_T_S = impl_->file.lookup(options.world_frame, header.frame_id, header,
                                                         options.tf_tolerance, out.tf_offset, why)) {
        frame.W_T_S = *W_T_S;
        out.frame = std::move(frame);
      } else {
        out.refusal = fmt::format("{}: no transform from {} to the world frame {} in the bag's /tf and /tf_static at "
                                  "{}.{:09d}: {}",
                                  out.name, io::quote_value(header.frame_id), io::quote_value(options.world_frame),
                                  header.sec, header.nsec, io::display_name(why));
      }
    } catch (const Error& e) {
      out.refusal = e.what();
    } catch (const std::bad_alloc&) {
      out.refusal = fmt::format("{}: out of memory decoding it", out.name);
    }
    return on_message(std::move(out));
  });
}

std::vector<Frame> BagReader::read_frames(const BagReadOptions& options) const {
  std::vector<Frame> frames;
  read(options, [&](BagMessage&& m) {
    if (!m.frame) throw Error(m.refusal);
    frames.push_back(std::move(*m.frame));
    return true;
  });
  return frames;
}

bool is_bag_file(const std::filesystem::path& path) { return path.extension() == ".bag"; }

}  // namespace cbostm
