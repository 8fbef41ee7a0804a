#pragma once
// The framing of a bag's records, checked before rosbag_storage reads the bag: every record's
// header and data length, and every header field's length, must lie within what holds it. Debian's
// rosbag_storage trusts them (ros::Header::parse reads a field's claimed length, up to 1 MB, past
// the end of its buffer: found by fuzz_bag), so a corrupt or hostile bag is refused here, with the
// byte offset, instead. Top-level records, uncompressed chunks' records and connection headers
// are checked; the records inside bz2/lz4 chunks are not (the decompressors check their own bounds,
// but what they give rosbag is not checked). A streaming pass: it seeks over message data.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace cbostm::bag {

// Throws cbostm::Error "<name>: not a readable ROS bag: <what, at which byte>".
void check_bag_records(const std::filesystem::path& path, const std::string& name);

// The same check over a bag's bytes in memory (fuzz_bag_messages checks it without a file).
void check_bag_record_bytes(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace cbostm::bag
