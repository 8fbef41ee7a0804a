#include "template_fixtures.hpp"

#include <cbostm/eval/dataset.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/synth/dataset.hpp>

namespace cbostm::test {

Template template_with_bits(const std::string& object_id, const std::string& label,
                            std::initializer_list<std::size_t> set) {
  Template t;
  t.object_id = object_id;
  t.label = label;
  t.bits = Signature(350);
  for (std::size_t i : set) t.bits.set(i);
  return t;
}

std::vector<const Template*> pointers(const std::vector<Template>& templates) {
  std::vector<const Template*> p;
  for (const auto& t : templates) p.push_back(&t);
  return p;
}

void write_window_dataset(const std::filesystem::path& out, std::uint64_t seed, int train, int test) {
  synth::DatasetOptions d;
  d.out = out;
  d.seed = seed;
  d.train = train;
  d.test = test;
  d.scenes = {"window"};
  (void)synth::write_dataset(d);
}

std::vector<Template> record_split(const std::filesystem::path& dataset, const Site& site, const ObjectSpec& object,
                                   const std::string& split) {
  std::vector<Template> ts;
  for (const auto& f : list_split(dataset, split, site)) {
    if (f.object_id != object.id) continue;
    const Frame frame = read_frame(f.file);
    ts.push_back(record_template(frame, frame.W_T_S, object, f.label, "", "2026-12-12T00:00:00Z"));
  }
  return ts;
}

}  // namespace cbostm::test
