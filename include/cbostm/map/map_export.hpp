#pragma once
// The semantic map as a file another robot or a dashboard can read (JSON or YAML: every object's
// current state and every alert), and its observations as a predictions CSV for `cboscan metrics`.
// Formats in docs/semantic-map.md.
#include <cbostm/map/anomaly.hpp>
#include <cbostm/eval/metrics.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/map/site_alerts.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm {

enum class MapExportFormat { json, yaml, csv };
// Throws cbostm::Error for a name other than json, yaml or csv.
[[nodiscard]] MapExportFormat map_export_format_from_string(std::string_view name);

// JSON or YAML text of the whole map (objects, alerts, counts); csv: the predictions CSV.
[[nodiscard]] std::string map_export(const SemanticMap& map, MapExportFormat format);
// Atomic: the file appears complete or not at all.
void write_map_export(const SemanticMap& map, MapExportFormat format, const std::filesystem::path& path);

// Observations whose frame had a truth label for the object, as predictions (truth, predicted label).
[[nodiscard]] std::vector<Prediction> map_predictions(const SemanticMap& map);

// One-line JSON of an object's current state, an alert, an observation, and a patrol alert event.
[[nodiscard]] std::string map_object_json(const MapObject& o);
[[nodiscard]] std::string map_alert_json(const MapAlert& a);
[[nodiscard]] std::string map_observation_json(const MapObservation& o);
[[nodiscard]] std::string site_alert_json(const SiteAlert& a);
[[nodiscard]] std::string alert_event_json(const AlertEvent& e, const std::string& model, const std::string& frame);

// "2025-12-12T12:00:00.000Z" for seconds since the epoch.
[[nodiscard]] std::string iso8601_utc(double unix_seconds);

}  // namespace cbostm
