#pragma once
// How a reader says that a file is beyond one of the ReadLimits: the limit's value and the two
// ways to raise it, so that a user with a legitimately large file knows what to do.
#include <cstdint>
#include <string>

namespace cbostm::io {

enum class Limit { points, data_bytes, header_bytes, header_lines, fields };

// "more than the limit of N <unit> (raise ReadLimits::max_... or CBOSTM_READ_MAX_...)"
[[nodiscard]] std::string beyond_limit(Limit which, std::uint64_t value);

}  // namespace cbostm::io
