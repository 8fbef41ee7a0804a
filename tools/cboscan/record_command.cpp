// cboscan record: store labelled templates of one object.
#include "cli_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <cbostm/match/classifier.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/pose/object_pose.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/match/recorder.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <memory>
#include <optional>

namespace cboscan {
namespace {

struct RecordOptions {
  std::vector<std::string> files;
  std::string site;
  std::string object;
  std::string label;
  std::string templates;
  bool reference = false;
  std::string reference_model;
  std::vector<double> reference_pose;
  SensorPoseOptions pose;
  DepthImageOptions depth;
  bool quiet = false;
};

void run(const RecordOptions& o) {
  const cbostm::Site site = cbostm::load_site(o.site);
  const cbostm::ObjectSpec& object = site.object(o.object);
  const cbostm::TemplateStore store(templates_dir(o.templates, site));
  // Read and check every frame before writing any template: a bad file leaves the store as it was.
  std::vector<cbostm::Template> recorded;
  std::vector<std::vector<Eigen::Vector3f>> references;
  const std::string now = utc_now_iso8601();
  std::optional<cbostm::Frame> model;
  if (!o.reference_model.empty()) model = cbostm::read_frame(o.reference_model);  // before any write
  // The reference's object frame O: as given; else a model's own VIEWPOINT (where its O stands);
  // else the area's frame (an unmoved object then reports the area's pose).
  const Eigen::Isometry3d W_T_O =
      !o.reference_pose.empty()
          ? cbostm::pose_from_xyz_rpy_deg({o.reference_pose[0], o.reference_pose[1], o.reference_pose[2]},
                                          {o.reference_pose[3], o.reference_pose[4], o.reference_pose[5]})
      : model && !model->W_T_S.isApprox(Eigen::Isometry3d::Identity()) ? model->W_T_S
                                                                       : object.area.W_T_A();
  const auto paths = expand_frame_paths(o.files);
  std::optional<ProgressBar> bar;
  if (paths.size() > 1) bar.emplace(paths.size(), "reading", o.quiet);
  for (const auto& path : paths) {
    const cbostm::Frame frame = o.depth.read(path, site, o.pose.robot);
    const Eigen::Isometry3d W_T_S = o.pose.W_T_S(site, frame);
    recorded.push_back(cbostm::record_template(frame, W_T_S, object, o.label, o.pose.robot, now));
    if (o.reference) {
      references.push_back(cbostm::crop_to_area(frame.points, W_T_S, object.area));
      if (references.back().size() < 10)
        throw cbostm::Error(fmt::format("{}: --reference: only {} points in the area of {}", path.string(),
                                        references.back().size(), object.id));
    }
    if (recorded.back().points < object.min_area_points)
      fmt::print(stderr, "cboscan: warning: {}: only {} points in the area of {} (min_area_points {})\n",
                 path.string(), recorded.back().points, object.id, object.min_area_points);
    if (bar) bar->tick(path.string());
  }
  bar.reset();  // ends the bar's line before the templates are listed
  // All of this run's files are stored, or none (docs/templates.md#batches).
  cbostm::TemplateBatch batch(store.dir());
  for (const auto& note : batch.recovered()) fmt::print(stderr, "cboscan: record: {}\n", note);
  std::filesystem::path model_copy;  // one copy of the model, named by every template of this run
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    cbostm::Template& t = recorded[i];
    const auto file = store.path_for(t);
    if (o.reference) {  // the cloud first, so a template never names a missing file
      t.reference = batch.stage(cbostm::reference_cloud_file(file));
      cbostm::write_reference_cloud(t.reference, references[i], W_T_O);
    } else if (model) {
      if (model_copy.empty()) {
        model_copy = batch.stage(cbostm::reference_model_file(file));
        cbostm::write_reference_model(model_copy, *model, W_T_O);
      }
      t.reference = model_copy;
    }
    cbostm::write_template_file(batch.stage(file), t);
    lines.push_back(fmt::format("recorded {} {} from {}: {} of {} cells occupied, {} points -> {}\n", t.object_id,
                                t.label, t.source, t.bits.count(), t.bits.size(), t.points, file.string()));
  }
  batch.commit();
  for (const auto& line : lines) fmt::print("{}", line);
  // While the robot is still there: say so when one template alone now sets the `auto` threshold.
  const auto& rule = object.reject_below;
  if (rule.kind == cbostm::RejectRule::Kind::automatic ||
      std::any_of(rule.per_label.begin(), rule.per_label.end(),
                  [](const auto& p) { return p.kind == cbostm::RejectRule::Kind::automatic; })) {
    cbostm::TemplateStore now_stored(store.dir(), cbostm::TemplateStore::OnBadFile::skip);
    now_stored.refresh(site);
    const cbostm::ObjectMatcher matcher(object, now_stored.for_object(object.id));
    if (matcher.threshold_outlier()) fmt::print(stderr, "cboscan: warning: {}\n", *matcher.threshold_outlier());
  }
}

}  // namespace

void add_record_command(CLI::App& app) {
  auto opts = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand("record", "Record labelled templates of one object from depth frames");
  cmd->add_option("files", opts->files, "Frames (.pcd, .ply, depth images .png .tif .pgm) or directories of frames")->required();
  cmd->add_option("--site", opts->site, "Site file (YAML)")->required();
  cmd->add_option("--object", opts->object, "Object id in the site file")->required();
  cmd->add_option("--label", opts->label, "What the frames show, one of the object's labels")->required();
  cmd->add_option("--templates", opts->templates, "Template store directory (default: templates/ beside the site file)");
  cmd->add_flag("--reference", opts->reference,
                 "Also keep the area's points as a reference cloud for pose estimation (beside the template)");
  cmd->add_option("--reference-model", opts->reference_model,
                  "Use this model of the object (.pcd/.ply, points in its own frame O, outward normals if any) as the "
                  "reference for pose estimation, placed by --reference-pose or else by the file's own VIEWPOINT")
      ->check(CLI::ExistingFile)
      ->excludes("--reference");
  cmd->add_option("--reference-pose", opts->reference_pose,
                  "World pose of the object frame in the reference, x,y,z,roll,pitch,yaw (m, deg); default: a model's VIEWPOINT, "
                  "else the area's frame. "
                  "For a hinged object: the closed leaf")
      ->delimiter(',')
      ->expected(6);
  cmd->add_flag("--quiet", opts->quiet, "No progress on stderr");
  opts->pose.add_to(*cmd);
  opts->depth.add_to(*cmd);
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
