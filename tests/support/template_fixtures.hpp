#pragma once
// Templates for tests: hand-set bits for a rule's corner cases, or recorded from a dataset's split
// as `cboscan record` would.
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace cbostm::test {

// A template of `object_id` on a 7x5x10 grid (350 cells) with only the `set` bits occupied.
[[nodiscard]] Template template_with_bits(const std::string& object_id, const std::string& label,
                                          std::initializer_list<std::size_t> set);

[[nodiscard]] std::vector<const Template*> pointers(const std::vector<Template>& templates);

// A dataset of the simulated window alone (`cboscan synth --scenes window`), `train` and `test`
// 640x480 frames per label, written under `out`.
void write_window_dataset(const std::filesystem::path& out, std::uint64_t seed, int train, int test);

// One template per frame of `object` in the dataset's `split` (train/ or test/), with the frame's
// own W_T_S, shifted reads included where the object searches shifts.
[[nodiscard]] std::vector<Template> record_split(const std::filesystem::path& dataset, const Site& site,
                                                 const ObjectSpec& object, const std::string& split = "train");

}  // namespace cbostm::test
