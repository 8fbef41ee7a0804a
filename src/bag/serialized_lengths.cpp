#include "bag/serialized_lengths.hpp"

namespace cbostm::bag {
namespace {

// Walks serialized bytes; any step past the end makes it not ok (and every later step a no-op).
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : p_(data), left_(size) {}
  [[nodiscard]] bool ok() const { return ok_; }

  void skip(std::uint64_t n) {
    if (!ok_ || n > left_) {
      ok_ = false;
      return;
    }
    p_ += n;
    left_ -= static_cast<std::size_t>(n);
  }
  std::uint32_t u32() {
    if (!ok_ || left_ < 4) {
      ok_ = false;
      return 0;
    }
    const std::uint32_t v = static_cast<std::uint32_t>(p_[0]) | static_cast<std::uint32_t>(p_[1]) << 8 |
                            static_cast<std::uint32_t>(p_[2]) << 16 | static_cast<std::uint32_t>(p_[3]) << 24;
    skip(4);
    return v;
  }
  // A string, or an array of fixed-size elements: u32 count, then count * element bytes.
  void sized(std::uint64_t element_bytes) { skip(std::uint64_t{u32()} * element_bytes); }
  void header() {
    skip(12);  // seq, stamp
    sized(1);  // frame_id
  }

 private:
  const std::uint8_t* p_;
  std::size_t left_;
  bool ok_ = true;
};

}  // namespace

bool serialized_lengths_fit(const std::uint8_t* data, std::size_t size, SerializedType type) {
  Cursor c(data, size);
  switch (type) {
    case SerializedType::point_cloud2: {
      c.header();
      c.skip(8);  // height, width
      const std::uint32_t fields = c.u32();
      for (std::uint32_t i = 0; i < fields && c.ok(); ++i) {
        c.sized(1);  // name
        c.skip(9);   // offset, datatype, count
      }
      c.skip(9);  // is_bigendian, point_step, row_step
      c.sized(1);  // data
      break;
    }
    case SerializedType::image:
      c.header();
      c.skip(8);
      c.sized(1);  // encoding
      c.skip(5);   // is_bigendian, step
      c.sized(1);  // data
      break;
    case SerializedType::compressed_image:
      c.header();
      c.sized(1);  // format
      c.sized(1);  // data
      break;
    case SerializedType::camera_info:
      c.header();
      c.skip(8);
      c.sized(1);  // distortion_model
      c.sized(8);  // D
      break;
    case SerializedType::tf_message: {
      const std::uint32_t transforms = c.u32();
      for (std::uint32_t i = 0; i < transforms && c.ok(); ++i) {
        c.header();
        c.sized(1);    // child_frame_id
        c.skip(7 * 8);  // translation, rotation
      }
      break;
    }
  }
  return c.ok();
}

}  // namespace cbostm::bag
