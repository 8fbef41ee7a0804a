#include <cbostm/map/patrol_input.hpp>

#include "match/yaml_util.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/io/depth_image.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <regex>

namespace cbostm {
namespace {

std::optional<double> full_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

double mtime_seconds(const std::filesystem::path& p) {
  const auto t = std::filesystem::last_write_time(p);
  const auto sys = std::filesystem::file_time_type::clock::to_sys(t);
  return std::chrono::duration<double>(sys.time_since_epoch()).count();
}

}  // namespace

const char* to_string(StampSource s) {
  switch (s) {
    case StampSource::sidecar: return "sidecar";
    case StampSource::file_name: return "file name";
    case StampSource::mtime: return "mtime";
  }
  return "?";
}

bool is_frame_file(const std::filesystem::path& path) {
  const auto ext = path.extension();
  return ext == ".pcd" || ext == ".ply" || is_depth_image_path(path);
}

std::optional<std::filesystem::path> frame_sidecar(const std::filesystem::path& frame) {
  std::filesystem::path truth = frame;
  truth.replace_extension(".truth.yaml");
  std::error_code ec;
  if (std::filesystem::is_regular_file(truth, ec)) return truth;
  std::filesystem::path plain = frame;
  plain.replace_extension(".yaml");
  if (std::filesystem::is_regular_file(plain, ec)) return plain;
  return std::nullopt;
}

std::optional<double> stamp_from_file_name(const std::filesystem::path& frame) {
  const std::string stem = frame.stem().string();
  static const std::regex iso(R"((\d{4})(\d{2})(\d{2})T(\d{2})(\d{2})(\d{2})(\.\d+)?)");
  std::smatch m;
  if (std::regex_search(stem, m, iso)) {
    std::tm tm{};
    tm.tm_year = std::stoi(m[1]) - 1900;
    tm.tm_mon = std::stoi(m[2]) - 1;
    tm.tm_mday = std::stoi(m[3]);
    tm.tm_hour = std::stoi(m[4]);
    tm.tm_min = std::stoi(m[5]);
    tm.tm_sec = std::stoi(m[6]);
    const double frac = m[7].matched ? std::stod("0" + m[7].str()) : 0.0;
    return static_cast<double>(timegm(&tm)) + frac;
  }
  const auto underscore = stem.rfind('_');
  const std::string last = underscore == std::string::npos ? stem : stem.substr(underscore + 1);
  const auto dot = last.find('.');
  const std::size_t integer_digits = dot == std::string::npos ? last.size() : dot;
  if (integer_digits >= 9)
    if (const auto v = full_number(last)) return v;
  return std::nullopt;
}

PatrolFrameInfo read_patrol_frame_info(const std::filesystem::path& frame) {
  PatrolFrameInfo info;
  info.path = frame;
  if (const auto side = frame_sidecar(frame)) {
    info.sidecar = *side;
    const YAML::Node root = yaml::load_file(*side);
    const yaml::Reader r(*side);
    if (!root.IsMap()) r.fail(root, "sidecar", "expected a map (stamp, robot, base_pose, ...)");
    if (root["stamp"].IsDefined()) {
      info.stamp = r.number(root, "stamp");
      info.stamp_source = StampSource::sidecar;
    }
    if (root["robot"].IsDefined()) info.robot = r.string(root, "robot");
    if (const YAML::Node bp = root["base_pose"]; bp.IsDefined()) {
      if (!bp.IsMap()) r.fail(bp, "base_pose", "expected { xyz: [x, y, z], rpy: [roll, pitch, yaw] }");
      const Eigen::Vector3d rpy = bp["rpy"].IsDefined() ? r.vec3(bp, "rpy") : Eigen::Vector3d::Zero();
      info.base_pose = pose_from_xyz_rpy_deg(r.vec3(bp, "xyz"), rpy);
    }
    if (root["object"].IsDefined()) info.truth_object = r.string(root, "object");
    if (root["label"].IsDefined()) info.truth_label = r.string(root, "label");
  }
  if (info.stamp_source != StampSource::sidecar) {
    if (const auto s = stamp_from_file_name(frame)) {
      info.stamp = *s;
      info.stamp_source = StampSource::file_name;
    } else {
      std::error_code ec;
      if (!std::filesystem::exists(frame, ec)) throw Error(fmt::format("{}: no such frame", frame.string()));
      info.stamp = mtime_seconds(frame);
      info.stamp_source = StampSource::mtime;
    }
  }
  return info;
}

PatrolFrameList list_patrol_frames(const std::vector<std::filesystem::path>& inputs) {
  PatrolFrameList out;
  std::vector<std::filesystem::path> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (std::filesystem::is_directory(in, ec)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(in, ec))
        if (e.is_regular_file() && is_frame_file(e.path())) files.push_back(e.path());
    } else if (std::filesystem::exists(in, ec)) {
      files.push_back(in);
    } else {
      throw Error(fmt::format("{}: no such file or directory", in.string()));
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  for (const auto& f : files) {
    try {
      out.frames.push_back(read_patrol_frame_info(f));
    } catch (const Error& e) {
      out.refused.emplace_back(f, e.what());
    }
  }
  std::stable_sort(out.frames.begin(), out.frames.end(), [](const PatrolFrameInfo& a, const PatrolFrameInfo& b) {
    return a.stamp < b.stamp;
  });
  return out;
}

}  // namespace cbostm
