#pragma once
// The one-frame API: a site, its templates and a frame with the sensor's pose in; for every object
// the frame shows, its label, score, runner-up, rejection, pose and opening out. `cboscan
// classify`, `eval`, `patrol` and `peers` all answer through it, so a program that links it gets
// the CLI's answers. docs/building.md shows it in use.
//
//   cbostm::Inspector inspector("site.yaml", "templates");
//   const cbostm::FrameInspection r = inspector.inspect(view, W_T_S);
//   if (!r.ok()) log(r.message);
//   for (const auto& o : r.objects) use(o.object_id(), o.label, o.pose);
#include <cbostm/core/frame_view.hpp>
#include <cbostm/match/classifier.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>
#include <cbostm/pose/object_pose.hpp>
#include <cbostm/pose/pose_estimate.hpp>

#include <Eigen/Geometry>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm {

// Whether an object got a pose. The one pose policy (docs/pose.md, "Which reference"): only an
// object with a reference recorded on one of its templates is posed; a match rejected as none of
// the known shapes is not (there is nothing to fit); the reference is ObjectPoser::choose_reference's.
enum class PoseStatus {
  no_reference,  // none of the object's templates keeps a reference: poses were never asked for
  not_tried,     // rejected match, or no reference of a state like the winner's (pose_reason says which)
  found,
  not_found,     // the estimator found none it trusts, the reference cannot be read or was refused, or a
                 // hinged object has no reference of its closed leaf (pose_reason says which)
};
[[nodiscard]] const char* to_string(PoseStatus s);

// One object in one frame: what the templates say, and the answer.
struct ObjectInspection {
  Classification match;  // the templates' verdict: best label, score, runner-up, rejection, points
  // The answer: match.label, or for a hinged object with `angles` the label of its measured opening.
  std::string label;
  bool label_from_angle = false;  // `label` comes from the opening, not from match.best_match
  std::string state;              // the object's state of `label` (site file `states`)
  PoseStatus pose_status = PoseStatus::no_reference;
  std::optional<PoseEstimate> pose;  // with PoseStatus::found
  std::string pose_reason;           // why there is no pose; empty with one or with no_reference
  // Where the object belongs: the W_T_O its reference was recorded at (with a reference chosen).
  std::optional<Eigen::Isometry3d> reference_W_T_O;

  [[nodiscard]] const std::string& object_id() const { return match.object_id; }
  // A pose was to be had and is missing (PoseStatus::not_found): what cboscan logs as "no pose". A
  // rejected match, or an object in a state without a reference, is no news.
  [[nodiscard]] bool pose_missing() const { return pose_status == PoseStatus::not_found; }
};

struct FrameInspection {
  enum class Status {
    ok,              // every object the frame shows is in `objects`
    no_templates,    // the store holds no template of any object (of `only`, with it): nothing to match
    nothing_in_view  // no object with templates is in view (fewer than min_area_points in every area)
  };
  Status status = Status::ok;
  std::string message;  // with a status other than ok: what is wrong, naming the frame or store
  std::vector<ObjectInspection> objects;

  [[nodiscard]] bool ok() const { return status == Status::ok; }
};

struct InspectOptions {
  // Only this object, even if the frame barely shows it. An id the site does not know throws.
  std::optional<std::string> object;
  // Fit poses from this sensor pose instead (an evaluation against the true sensor pose); the
  // voxels still use the W_T_S given to inspect().
  std::optional<Eigen::Isometry3d> pose_W_T_S;
};

class Inspector {
 public:
  // Loads the site file and the template store (a folder; missing or empty gives
  // FrameInspection::Status::no_templates until templates appear and refresh() sees them).
  // Throws cbostm::Error for a bad site file or a template that does not fit it.
  Inspector(const std::filesystem::path& site_file, const std::filesystem::path& templates_dir);
  // A site and store the caller keeps (both must outlive the inspector); refresh() re-reads the store.
  Inspector(const Site& site, TemplateStore& store);
  // A fixed set of templates (e.g. recorded in memory by an evaluation), copied in.
  Inspector(const Site& site, std::vector<Template> templates);
  ~Inspector();
  Inspector(Inspector&&) noexcept;
  Inspector& operator=(Inspector&&) = delete;
  Inspector(const Inspector&) = delete;
  Inspector& operator=(const Inspector&) = delete;

  // Every object in view of `frame` (points in the sensor frame S) seen from W_T_S (p_W = W_T_S p_S).
  // Safe to call from several threads at once (not together with refresh()).
  [[nodiscard]] FrameInspection inspect(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                        const InspectOptions& options = {}) const;
  // The same, with the view's own W_T_S (a PCD's VIEWPOINT); throws cbostm::Error without one.
  [[nodiscard]] FrameInspection inspect(const FrameView& frame, const InspectOptions& options = {}) const;

  // Re-reads the template store if a file changed; true if it did (and thresholds were recomputed).
  bool refresh();

  // Reads and prepares the reference cloud kept with `t` (a template of `object`) now, rather than
  // in the first frame that needs it. Throws cbostm::Error when it cannot be read.
  void load_reference(const ObjectSpec& object, const Template& t) const;
  // Never fits the reference file `reference` again: an object that would be posed with it gets
  // PoseStatus::not_found and `reason` (e.g. the process died reading it, as a patrol's crash-only
  // bookkeeping tells). Not while another thread inspects.
  void refuse_reference(const std::filesystem::path& reference, std::string reason);

  [[nodiscard]] const Site& site() const;
  [[nodiscard]] const SiteClassifier& classifier() const;
  // The store's folder; empty for a fixed set of templates.
  [[nodiscard]] std::filesystem::path templates_dir() const;
  [[nodiscard]] std::size_t template_count() const { return classifier().template_count(); }

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// One object's answer as the JSON object of `cboscan classify --json` (docs/building.md lists the keys).
[[nodiscard]] std::string inspection_json(const ObjectInspection& o, std::string_view file);

// One frame's answer, for a stream of frames (cbostm_node publishes one per message).
struct FrameAnswer {
  std::string_view source;   // e.g. "/camera/depth/points@1765540800.250000000"
  std::optional<double> stamp;
  std::string_view status;   // "processed", or "skipped" with `reason`
  std::string_view reason;
  std::optional<double> latency_ms;  // message in to answer out, where the caller measured it
  const std::vector<ObjectInspection>& objects;
};
// {"source", "stamp", "status", "reason" (if any), "latency_ms" (if measured), "objects": [the
// inspection_json object of each, "file" being the source]}, on one line.
[[nodiscard]] std::string frame_answer_json(const FrameAnswer& answer);

}  // namespace cbostm
