// Patrol streams: robots visiting the objects in turns while the objects' states change at known
// times, for the semantic map.
#include <cbostm/synth/dataset.hpp>

#include "util/atomic_file.hpp"
#include <cbostm/core/error.hpp>

#include "dataset_io.hpp"
#include "seed.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <random>

namespace cbostm::synth {
namespace {

struct Change {
  double time;
  std::string object;
  std::string from;
  std::string to;
};

struct Visit {
  double time;
  std::size_t robot;
  std::size_t object;
  std::size_t index;  // per robot
};

// The states one object goes through: (from time, state), sorted by time.
using Timeline = std::vector<std::pair<double, ObjectState>>;

const ObjectState& state_at(const Timeline& timeline, double t) {
  auto it = std::upper_bound(timeline.begin(), timeline.end(), t,
                             [](double time, const auto& entry) { return time < entry.first; });
  return std::prev(it)->second;
}

}  // namespace

PatrolSummary write_patrol(const PatrolOptions& o) {
  if (!(o.hours > 0.0) || o.hours > 1000.0) throw Error(fmt::format("synth: hours: {} is not in (0, 1000]", o.hours));
  if (!(o.visit_seconds >= 1.0)) throw Error(fmt::format("synth: visit_seconds: {} is below 1", o.visit_seconds));
  if (o.train < 0 || o.train > 100000) throw Error(fmt::format("synth: train: {} frames per label is not in 0..100000", o.train));
  o.sensor.validate();
  o.occluders.validate();
  const World world = standard_world(o.scenes, o.robots, o.seed, o.noise, {.areas = o.areas});
  detail::prepare_output(o.out, o.force);
  write_file_atomically(o.out / "site.yaml", site_yaml(world));
  // Models of the objects that have one (the doors' leaves): `cboscan record --reference-model`.
  detail::write_references(o.out, world);
  PatrolSummary summary;

  // Templates, recorded before the patrol. A dataset's train/ split takes each label at its nominal
  // set-up only (a door exactly closed, sashes 60-90 deg open), but the stream draws states from each
  // label's whole range (a "closed" door up to 11 deg ajar, a sash open from 25 deg), and templates of
  // the nominal set-ups alone read a door 7 deg ajar as open_22.5 and a sash open 30 deg as closed
  // (docs/patrol.md). So every other template takes a state from the whole range, the others the
  // nominal set-up (which also keeps every set-up, e.g. one sash wide open, covered). No passers-by.
  std::size_t counter = 0;
  std::size_t template_total = 0;
  for (const ObjectSetup& object : world.objects)
    for (const std::string& label : object.labels)
      if (label != "obstructed") template_total += static_cast<std::size_t>(std::max(o.train, 0));
  o.progress.begin_phase("templates", template_total);
  for (const ObjectSetup& object : world.objects) {
    for (const std::string& label : object.labels) {
      if (label == "obstructed") continue;
      const std::uint64_t stream = mix_seed(o.seed, detail::text_hash(fmt::format("templates/{}/{}", object.id, label)));
      for (int i = 0; i < o.train; ++i, ++counter) {
        FrameRequest req;
        req.object = object.id;
        req.label = label;
        req.robot = world.robots[static_cast<std::size_t>(i) % world.robots.size()].name;
        req.seed = mix_seed(stream, static_cast<std::uint64_t>(i));
        req.split = Split::train;
        req.variant = i / static_cast<int>(world.robots.size());
        std::mt19937_64 state_rng(req.seed);
        req.state = sample_state(object, label, i % 2 == 0 ? Split::train : Split::test, state_rng, req.variant);
        req.stamp = o.start_stamp - 3600.0 + 2.0 * static_cast<double>(counter);  // the hour before the patrol
        req.sensor = o.sensor;
        req.clutter_probability = o.clutter_probability;
        const std::string name = fmt::format("{}_{:06d}", req.robot, counter);
        detail::write_frame(o.out / "templates-train" / object.id / label, name, render_object_frame(world, req));
        ++summary.template_frames;
        o.progress.done(fmt::format("templates-train/{}/{}/{}.pcd", object.id, label, name));
      }
    }
  }
  o.progress.end_phase();

  // State timelines: a Poisson process of changes per object, each to another label.
  const double t0 = o.start_stamp;
  const double t1 = t0 + o.hours * 3600.0;
  std::mt19937_64 rng(mix_seed(o.seed, detail::text_hash("patrol/states")));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Timeline> timelines;
  std::vector<Change> changes;
  std::string initial;
  for (const ObjectSetup& object : world.objects) {
    Timeline tl;
    // Most objects start in their usual state (the first label: closed, open, present, present).
    const std::string& first = uniform(rng) < 0.7 ? object.labels.front()
                                                  : object.labels[static_cast<std::size_t>(uniform(rng) * object.labels.size()) %
                                                                  object.labels.size()];
    tl.emplace_back(-1e300, sample_state(object, first, Split::test, rng));
    initial += fmt::format("  {}: {}\n", object.id, first);
    if (o.change_per_hour > 0.0 && object.labels.size() > 1) {
      std::exponential_distribution<double> gap(o.change_per_hour / 3600.0);
      for (double t = t0 + gap(rng); t < t1; t += gap(rng)) {
        const std::string from = tl.back().second.label;
        std::string to = from;
        while (to == from) to = object.labels[static_cast<std::size_t>(uniform(rng) * object.labels.size()) % object.labels.size()];
        tl.emplace_back(t, sample_state(object, to, Split::test, rng));
        changes.push_back({t, object.id, from, to});
      }
    }
    timelines.push_back(std::move(tl));
  }
  std::sort(changes.begin(), changes.end(), [](const Change& a, const Change& b) { return a.time < b.time; });

  // Visits: every visit_seconds each robot inspects the next object, robots staggered in time and
  // starting at different objects.
  std::vector<Visit> visits;
  const std::size_t R = world.robots.size();
  const std::size_t K = world.objects.size();
  for (std::size_t r = 0; r < R; ++r) {
    std::size_t index = 0;
    for (double t = t0 + o.visit_seconds * static_cast<double>(r) / static_cast<double>(R); t < t1;
         t += o.visit_seconds, ++index)
      visits.push_back({t + 5.0 * uniform(rng), r, (r + index) % K, index});
  }
  std::sort(visits.begin(), visits.end(), [](const Visit& a, const Visit& b) { return a.time < b.time; });

  o.progress.begin_phase("stream", visits.size());
  for (const Visit& v : visits) {
    const ObjectSetup& object = world.objects[v.object];
    FrameRequest req;
    req.object = object.id;
    req.state = state_at(timelines[v.object], v.time);
    req.label = req.state->label;
    for (std::size_t k = 0; k < K; ++k)
      if (k != v.object) req.other_states[world.objects[k].id] = state_at(timelines[k], v.time);
    req.robot = world.robots[v.robot].name;
    req.seed = mix_seed(o.seed, detail::text_hash(fmt::format("stream/{}/{}", req.robot, v.index)));
    req.split = Split::test;
    req.stamp = v.time;
    req.sensor = o.sensor;
    req.person_probability = o.person_probability;
    req.clutter_probability = o.clutter_probability;
    req.occluders = o.occluders;
    const std::string name = fmt::format("{:.3f}", v.time);
    detail::write_frame(o.out / "stream" / req.robot, name, render_object_frame(world, req));
    ++summary.stream_frames;
    o.progress.done(fmt::format("stream/{}/{}.pcd", req.robot, name));
  }
  o.progress.end_phase();

  std::string y = fmt::format(
      "# State changes injected into the patrol stream (times in seconds since the epoch).\n"
      "start: {:.3f}\nend: {:.3f}\ninitial:\n{}changes:\n",
      t0, t1, initial);
  if (changes.empty()) y += "  []\n";
  for (const Change& c : changes)
    y += fmt::format("  - {{ time: {:.3f}, object: {}, from: {}, to: {} }}\n", c.time, c.object, c.from, c.to);
  write_file_atomically(o.out / "stream" / "changes.yaml", y);
  summary.changes = changes.size();
  write_file_atomically(o.out / "synth.yaml",
                        fmt::format("# How this patrol stream was made (cboscan synth --patrol).\nseed: {}\nhours: {}\n"
                                    "visit_seconds: {}\nchange_per_hour: {}\ntemplates_per_label: {}\nrobots: {}\n",
                                    o.seed, o.hours, o.visit_seconds, o.change_per_hour, o.train, o.robots) +
                            detail::describe_options(o.areas, o.occluders) + detail::describe(o.sensor, world));
  return summary;
}

}  // namespace cbostm::synth
