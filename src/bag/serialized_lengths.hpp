#pragma once
// Checks, before ROS deserializes a message, that every string and array length in its serialized
// bytes fits in what is left of them. ROS 1's serializer resizes a vector to the length a message
// claims before it checks the bytes are there, so a 20-byte message claiming a 4 GB array makes it
// allocate 4 GB (found by fuzz_bag). Only the types cbostm reads. Std only, C++17.
#include <cstddef>
#include <cstdint>

namespace cbostm::bag {

enum class SerializedType { point_cloud2, image, compressed_image, camera_info, tf_message };

[[nodiscard]] bool serialized_lengths_fit(const std::uint8_t* data, std::size_t size, SerializedType type);

}  // namespace cbostm::bag
