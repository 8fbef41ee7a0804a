#pragma once
// Reading and writing depth frames: PCD (ascii, binary, binary_compressed) and PLY. Headers are
// checked by our own parser (for line numbers); binary data is decoded directly (PCL's LZF for
// binary_compressed), ascii PCD and PLY go through PCL's readers. Nothing of PCL shows here.
#include <cbostm/core/frame.hpp>

#include <filesystem>

namespace cbostm {

// Reads a .pcd or .ply file. x, y and z may sit at any offset among other fields (label, rgb,
// normals, padding). Throws cbostm::Error naming the file (and the header line where it can) for
// a missing, truncated or malformed file, or one without float x/y/z fields. NaN/Inf points are
// kept as NaN so organised frames keep their shape; the crop drops them.
[[nodiscard]] Frame read_frame(const std::filesystem::path& path);

enum class PcdEncoding { ascii, binary, binary_compressed };

// Writes an organised (or unorganised) frame as PCD with fields x y z and VIEWPOINT = W_T_S.
// Atomic: the file appears complete or not at all.
void write_pcd(const std::filesystem::path& path, const Frame& frame,
               PcdEncoding encoding = PcdEncoding::binary_compressed);

}  // namespace cbostm
