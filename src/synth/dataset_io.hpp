#pragma once
// Pieces shared by the dataset and the patrol-stream writers.
#include <cbostm/synth/sensor_model.hpp>
#include <cbostm/synth/world.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace cbostm::synth::detail {

// Refuses an output directory that exists and is not empty (unless force), or is a file.
void prepare_output(const std::filesystem::path& out, bool force);
// Writes NAME.pcd and NAME.truth.yaml into dir.
void write_frame(const std::filesystem::path& dir, const std::string& name, const SynthFrame& frame);
// A stable 64-bit hash of a text (FNV-1a), to seed a frame from its coordinates.
[[nodiscard]] std::uint64_t text_hash(std::string_view s);
// The sensor values and the robots' true mounts as YAML lines (for DIR/synth.yaml).
[[nodiscard]] std::string describe(const SensorModel& sensor, const World& world);
// The area and occluder options as YAML lines, empty for the defaults (standard areas, in-area
// occluders) so that a dataset made as before keeps its bytes.
[[nodiscard]] std::string describe_options(AreaStyle areas, const OccluderOptions& occluders);
// DIR/references/<object>.pcd for each object with a truth pose: the model sampled every 5 mm over
// all faces, points in O, VIEWPOINT = W_T_O of the reference pose (reference_models.hpp).
void write_references(const std::filesystem::path& out, const World& world);

}  // namespace cbostm::synth::detail
