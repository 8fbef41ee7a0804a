#pragma once
// The data section of an ascii PCD, parsed by us (PCL's PCDReader re-parsed a first value that
// looks like a header keyword as a header line, and crashed on such files).
#include <cbostm/core/frame.hpp>

#include "io/pcd_header.hpp"

#include <string>
#include <string_view>

namespace cbostm::io {

// Reads h.points point lines from `data` (the bytes after the DATA line) into frame.points (and
// frame.normals when h.has_normals). `more_follows`: the file goes on past `data` (it was cut at
// the data limit). Throws cbostm::Error naming the line for a short or long line, a non-number in
// x/y/z or a normal, or too few lines.
void decode_ascii_pcd(std::string_view data, bool more_follows, const PcdHeader& h, const std::string& name,
                      Frame& frame);

}  // namespace cbostm::io
