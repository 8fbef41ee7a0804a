// cboscan classify: the state of each object in view, per frame.
#include "cli_common.hpp"
#include "commands.hpp"

#include <cbostm/classifier.hpp>
#include <cbostm/error.hpp>
#include <cbostm/io.hpp>
#include <cbostm/json.hpp>
#include <cbostm/object_pose.hpp>
#include <cbostm/pose.hpp>

#include <fmt/core.h>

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
};

std::string json_line(const std::string& file, const cbostm::Classification& c) {
  cbostm::JsonWriter w;
  w.begin_object();
  w.key("file").value(file);
  w.key("object").value(c.object_id);
  w.key("model").value(c.model);
  w.key("label").value(c.label);
  w.key("score").value(c.score);
  if (c.runner_up.empty()) w.key("runner_up").null();
  else w.key("runner_up").value(c.runner_up);
  w.key("runner_up_score").value(c.runner_up_score);
  w.key("points").value(c.points);
  w.key("best_match").value(c.best_match);
  w.key("rejected").value(c.rejected);
  w.key("threshold").value(c.threshold);
  if (c.pose) {
    const Eigen::Vector3d xyz = c.pose->W_T_O.translation();
    const Eigen::Vector3d rpy = cbostm::rpy_deg_from_rotation(c.pose->W_T_O.linear());
    w.key("pose").begin_object();
    w.key("xyz").begin_array().value(xyz.x()).value(xyz.y()).value(xyz.z()).end_array();
    w.key("rpy").begin_array().value(rpy.x()).value(rpy.y()).value(rpy.z()).end_array();
    w.key("fitness").value(c.pose->fitness);
    w.end_object();
    if (c.pose->angle_deg) w.key("angle").value(*c.pose->angle_deg);
  }
  w.key("label_from").value(c.label_from_angle ? "angle" : "templates");
  w.end_object();
  return w.str();
}

void run(const ClassifyOptions& o) {
  const cbostm::Site site = cbostm::load_site(o.site);
  if (!o.object.empty()) (void)site.object(o.object);
  cbostm::TemplateStore store(templates_dir(o.templates, site));
  cbostm::SiteClassifier classifier(site, store);
  if (store.all().empty())
    throw cbostm::Error(fmt::format("{}: no templates; record some with `cboscan record`", store.dir().string()));
  cbostm::ObjectPoser poser;
  for (const auto& path : expand_frame_paths(o.files)) {
    const cbostm::Frame frame = cbostm::read_frame(path);
    const Eigen::Isometry3d W_T_S = o.pose.W_T_S(site, frame);
    auto results = classifier.classify(frame, W_T_S, o.object.empty() ? std::nullopt : std::optional<std::string>(o.object));
    if (results.empty()) fmt::print(stderr, "cboscan: {}: no object with templates in view\n", path.string());
    for (auto& c : results) {
      const std::string no_pose = poser.attach(c, site.object(c.object_id), store.for_object(c.object_id), frame, W_T_S);
      if (!no_pose.empty() && no_pose != "no reference recorded" && !o.json)
        fmt::print(stderr, "cboscan: {}: {}: no pose: {}\n", path.string(), c.object_id, no_pose);
      if (o.json) {
        fmt::print("{}\n", json_line(path.string(), c));
        continue;
      }
      fmt::print("{}  {} ({}): {}  score {:.3f}", path.string(), c.object_id, c.model, c.label, c.score);
      if (!c.runner_up.empty()) fmt::print("  runner-up {} {:.3f}", c.runner_up, c.runner_up_score);
      fmt::print("  points {}", c.points);
      if (c.rejected) fmt::print("  (best match {} below the reject threshold {:.3f})", c.best_match, c.threshold);
      if (c.pose) {
        const Eigen::Vector3d xyz = c.pose->W_T_O.translation();
        const Eigen::Vector3d rpy = cbostm::rpy_deg_from_rotation(c.pose->W_T_O.linear());
        fmt::print("  pose xyz {:.3f} {:.3f} {:.3f} m rpy {:.1f} {:.1f} {:.1f} deg fitness {:.2f}", xyz.x(), xyz.y(),
                   xyz.z(), rpy.x(), rpy.y(), rpy.z(), c.pose->fitness);
        if (c.pose->angle_deg) fmt::print("  angle {:.1f} deg", *c.pose->angle_deg);
      }
      if (c.label_from_angle && c.label != c.best_match) fmt::print("  (label from the angle; best template {})", c.best_match);
      fmt::print("\n");
    }
  }
}

}  // namespace

void add_classify_command(CLI::App& app) {
  auto opts = std::make_shared<ClassifyOptions>();
  CLI::App* cmd = app.add_subcommand("classify", "Classify the objects of the site in depth frames");
  cmd->add_option("files", opts->files, "Frames (.pcd, .ply) or directories of frames")->required();
  cmd->add_option("--site", opts->site, "Site file (YAML)")->required();
  cmd->add_option("--templates", opts->templates, "Template store directory (default: templates/ beside the site file)");
  cmd->add_option("--object", opts->object, "Classify only this object, even if the frame barely shows it");
  cmd->add_flag("--json", opts->json, "One JSON object per line and object");
  opts->pose.add_to(*cmd);
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
