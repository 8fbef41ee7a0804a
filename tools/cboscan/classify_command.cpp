// cboscan classify: the state of each object in view, per frame.
#include "bag_input.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/io/frame_io.hpp>

#include <fmt/core.h>

#include <cmath>

#include <memory>

namespace cboscan {
namespace {

struct ClassifyOptions {
  std::vector<std::string> files;
  std::string site;
  std::string templates;
  std::string object;
  bool json = false;
  SensorPoseOptions pose;
  DepthImageOptions depth;
  BagInputOptions bag;
};

void print_text(const std::string& file, const cbostm::ObjectInspection& o) {
  const cbostm::Classification& c = o.match;
  fmt::print("{}  {} ({}): {}  score {:.3f}", file, c.object_id, c.model, o.label, c.score);
  if (!c.runner_up.empty()) fmt::print("  runner-up {} {:.3f}", c.runner_up, c.runner_up_score);
  fmt::print("  points {}", c.points);
  if (c.visibility && c.visibility->obstructed) {
    const cbostm::AreaVisibility& v = *c.visibility;
    fmt::print("  ({:.0f} % of the area hidden", 100.0 * v.hidden_share);
    if (std::isfinite(v.blocker_depth))
      fmt::print(" by something {:.2f} m from the sensor, {:.2f} m in front of it", v.blocker_depth, v.blocker_gap);
    else
      fmt::print(": no return where the templates had one");
    fmt::print("; best match {} {:.3f})", c.best_match, c.score);
  } else if (c.rejected) {
    fmt::print("  (best match {} below the reject threshold {:.3f})", c.best_match, c.threshold);
  }
  if (c.visibility && !c.visibility->obstructed) fmt::print("  seen {:.0f} %", 100.0 * c.visibility->seen_share);
  if (o.pose) {
    const Eigen::Vector3d xyz = o.pose->W_T_O.translation();
    const Eigen::Vector3d rpy = cbostm::rpy_deg_from_rotation(o.pose->W_T_O.linear());
    fmt::print("  pose xyz {:.3f} {:.3f} {:.3f} m rpy {:.1f} {:.1f} {:.1f} deg fitness {:.2f}", xyz.x(), xyz.y(),
               xyz.z(), rpy.x(), rpy.y(), rpy.z(), o.pose->fitness);
    if (o.pose->angle_deg) fmt::print("  angle {:.1f} deg", *o.pose->angle_deg);
  }
  if (o.label_from_angle && o.label != c.best_match) fmt::print("  (label from the angle; best template {})", c.best_match);
  fmt::print("\n");
}

void run(const ClassifyOptions& o) {
  const cbostm::Site site = cbostm::load_site(o.site);
  if (!o.object.empty()) (void)site.object(o.object);
  cbostm::TemplateStore store(templates_dir(o.templates, site));
  const cbostm::Inspector inspector(site, store);
  cbostm::InspectOptions options;
  if (!o.object.empty()) options.object = o.object;
  if (inspector.template_count() == 0)
    throw cbostm::Error(fmt::format("{}: no templates; record some with `cboscan record`", store.dir().string()));
  const auto classify = [&](const cbostm::Frame& frame, const std::string& name) {
    const cbostm::FrameInspection r = inspector.inspect(frame, o.pose.W_T_S(site, frame), options);
    if (!r.ok()) {
      if (r.status == cbostm::FrameInspection::Status::no_templates) throw cbostm::Error(r.message);
      fmt::print(stderr, "cboscan: {}: no object with templates in view\n", name);
    }
    for (const auto& obj : r.objects) {
      if (o.json) {
        fmt::print("{}\n", cbostm::inspection_json(obj, name));
        continue;
      }
      if (obj.pose_missing()) fmt::print(stderr, "cboscan: {}: {}: no pose: {}\n", name, obj.object_id(), obj.pose_reason);
      print_text(name, obj);
    }
  };
  const std::vector<std::filesystem::path> paths = expand_frame_paths(o.files);
  // A bag with a message that cannot be a frame (no TF at its stamp, not a depth encoding) is
  // refused before anything is printed.
  for (const auto& path : paths)
    if (cbostm::is_bag_file(path)) {
      const cbostm::BagReader bag(path);
      bag.read(o.bag.read_options(bag, site), [](cbostm::BagMessage&& m) {
        if (!m.frame) throw cbostm::Error(m.refusal);
        return true;
      });
    }
  for (const auto& path : paths) {
    if (!cbostm::is_bag_file(path)) {
      classify(o.depth.read(path, site, o.pose.robot), path.string());
      continue;
    }
    // Every message of the topic, each named FILE.bag:/topic@stamp.
    const cbostm::BagReader bag(path);
    bag.read(o.bag.read_options(bag, site), [&](cbostm::BagMessage&& m) {
      if (const std::string note = tf_offset_note(m); !note.empty()) fmt::print(stderr, "cboscan: {}\n", note);
      classify(*m.frame, m.name);
      return true;
    });
  }
}

}  // namespace

void add_classify_command(CLI::App& app) {
  auto opts = std::make_shared<ClassifyOptions>();
  CLI::App* cmd = app.add_subcommand("classify", "Classify the objects of the site in depth frames");
  cmd->add_option("files", opts->files,
                  "Frames (.pcd, .ply, depth images .png .tif .pgm), directories of frames, or ROS bags (.bag)")
      ->required();
  cmd->add_option("--site", opts->site, "Site file (YAML)")->required();
  cmd->add_option("--templates", opts->templates, "Template store directory (default: templates/ beside the site file)");
  cmd->add_option("--object", opts->object, "Classify only this object, even if the frame barely shows it");
  cmd->add_flag("--json", opts->json, "One JSON object per line and object");
  opts->pose.add_to(*cmd);
  opts->depth.add_to(*cmd);
  opts->bag.add_to(*cmd);
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
