// cboscan record: store labelled templates of one object.
#include "cli_common.hpp"
#include "commands.hpp"

#include <cbostm/error.hpp>
#include <cbostm/io.hpp>
#include <cbostm/recorder.hpp>

#include <fmt/core.h>

#include <memory>

namespace cboscan {
namespace {

struct RecordOptions {
  std::vector<std::string> files;
  std::string site;
  std::string object;
  std::string label;
  std::string templates;
  SensorPoseOptions pose;
};

void run(const RecordOptions& o) {
  const cbostm::Site site = cbostm::load_site(o.site);
  const cbostm::ObjectSpec& object = site.object(o.object);
  const cbostm::TemplateStore store(templates_dir(o.templates, site));
  // Read and check every frame before writing any template: a bad file leaves the store as it was.
  std::vector<cbostm::Template> recorded;
  const std::string now = utc_now_iso8601();
  for (const auto& path : expand_frame_paths(o.files)) {
    const cbostm::Frame frame = cbostm::read_frame(path);
    recorded.push_back(cbostm::record_template(frame, o.pose.W_T_S(site, frame), object, o.label, o.pose.robot, now));
    if (recorded.back().points < object.min_area_points)
      fmt::print(stderr, "cboscan: warning: {}: only {} points in the area of {} (min_area_points {})\n",
                 path.string(), recorded.back().points, object.id, object.min_area_points);
  }
  for (const auto& t : recorded) {
    const auto file = store.add(t);
    fmt::print("recorded {} {} from {}: {} of {} cells occupied, {} points -> {}\n", t.object_id, t.label, t.source,
               t.bits.count(), t.bits.size(), t.points, file.string());
  }
}

}  // namespace

void add_record_command(CLI::App& app) {
  auto opts = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand("record", "Record labelled templates of one object from depth frames");
  cmd->add_option("files", opts->files, "Frames (.pcd, .ply) or directories of frames")->required();
  cmd->add_option("--site", opts->site, "Site file (YAML)")->required();
  cmd->add_option("--object", opts->object, "Object id in the site file")->required();
  cmd->add_option("--label", opts->label, "What the frames show, one of the object's labels")->required();
  cmd->add_option("--templates", opts->templates, "Template store directory (default: templates/ beside the site file)");
  opts->pose.add_to(*cmd);
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
