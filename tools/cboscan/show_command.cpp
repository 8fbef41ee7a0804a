// cboscan show: what the classifier saw of one object in one frame, as a PNG or SVG picture.
#include "cli_common.hpp"
#include "commands.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/eval/inspection_picture.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/match/closest_templates.hpp>

#include <fmt/core.h>

#include <memory>

namespace cboscan {
namespace {

struct ShowOptions {
  std::string frame;
  std::string site;
  std::string templates;
  std::string object;
  std::string out;
  double near_m = 0.5, far_m = 8.0;
  SensorPoseOptions pose;
  DepthImageOptions depth;
};

void run(const ShowOptions& o) {
  (void)cbostm::viz::picture_format(o.out);  // a bad extension is refused before any work
  const cbostm::Site site = cbostm::load_site(o.site);
  const cbostm::ObjectSpec& object = site.object(o.object);
  cbostm::TemplateStore store(templates_dir(o.templates, site));
  const cbostm::Inspector inspector(site, store);
  if (inspector.template_count() == 0)
    throw cbostm::Error(fmt::format("{}: no templates; record some with `cboscan record`", store.dir().string()));
  const cbostm::Frame frame = o.depth.read(o.frame, site, o.pose.robot);
  const Eigen::Isometry3d W_T_S = o.pose.W_T_S(site, frame);
  cbostm::InspectOptions only;
  only.object = o.object;
  const cbostm::FrameInspection r = inspector.inspect(frame, W_T_S, only);
  if (r.objects.empty()) throw cbostm::Error(fmt::format("{}: {}: {}", o.frame, o.object, r.message));
  const cbostm::ObjectInspection& inspection = r.objects.front();
  const cbostm::ObjectMatcher* matcher = inspector.classifier().matcher(o.object);
  if (!matcher) throw cbostm::Error(fmt::format("{}: no templates of {}", store.dir().string(), o.object));
  cbostm::write_inspection_picture(o.out, {.frame = frame,
                                           .W_T_S = W_T_S,
                                           .object = object,
                                           .inspection = inspection,
                                           .closest = cbostm::closest_templates(*matcher, inspection.match),
                                           .title = o.frame,
                                           .truth = std::nullopt,
                                           .scale = {o.near_m, o.far_m}});
  fmt::print("{}: {} {} (score {:.3f}); wrote {}\n", o.frame, o.object, inspection.label, inspection.match.score, o.out);
}

}  // namespace

void add_show_command(CLI::App& app) {
  auto opts = std::make_shared<ShowOptions>();
  CLI::App* cmd = app.add_subcommand(
      "show", "Draw what the classifier saw of one object in one frame: depth image, area, cells, closest templates");
  cmd->add_option("frame", opts->frame, "Frame (.pcd, .ply, depth image .png .tif .pgm)")->required();
  cmd->add_option("--site", opts->site, "Site file (YAML)")->required();
  cmd->add_option("--templates", opts->templates, "Template store directory (default: templates/ beside the site file)");
  cmd->add_option("--object", opts->object, "Object id in the site file")->required();
  cmd->add_option("--out", opts->out, "Picture to write: FILE.png or FILE.svg")->required();
  cmd->add_option("--near", opts->near_m, "Depth [m] of the colour scale's near end")->capture_default_str();
  cmd->add_option("--far", opts->far_m, "Depth [m] of the colour scale's far end")->capture_default_str();
  opts->pose.add_to(*cmd);
  opts->depth.add_to(*cmd);
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
