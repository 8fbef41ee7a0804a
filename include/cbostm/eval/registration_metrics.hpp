#pragma once
// How well per-frame registration (static_registration.hpp) put the sensor where it was: over an
// evaluation's test frames, the share it was applied to, why not elsewhere, and the sensor pose's
// error against the truth before and after (median, 95th percentile).
#include <cbostm/eval/evaluation.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cbostm {

// A terminal table: rows "position [m]" and "rotation [deg]" before and after, against the truth
// and against where the reference sits; then the frames not corrected, by reason.
[[nodiscard]] std::string registration_summary(const std::vector<RegistrationObservation>& observations);

// OUT/registration.csv: one row per observation (file, object, robot, applied, reason, fitness,
// fixed_directions, the eight errors). Atomic.
void write_registration_csv(const std::filesystem::path& path, const std::vector<RegistrationObservation>& observations);

}  // namespace cbostm
