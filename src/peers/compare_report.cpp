// The side-by-side tables of a PeerComparison: one row per model and method (seed table 5.16).
#include <cbostm/peers/compare.hpp>

#include "util/atomic_file.hpp"
#include "util/json.hpp"

#include "eval/table.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace cbostm::peers {
namespace {

struct FrameTimes {
  double median_ms = 0.0, p90_ms = 0.0, mean_ms = 0.0;
};

FrameTimes frame_times(std::vector<double> s) {
  FrameTimes t;
  if (s.empty()) return t;
  std::sort(s.begin(), s.end());
  const std::size_t n = s.size();
  t.median_ms = 1e3 * (n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]));
  t.p90_ms = 1e3 * s[std::min(n - 1, (n * 9) / 10)];
  double sum = 0.0;
  for (double v : s) sum += v;
  t.mean_ms = 1e3 * sum / static_cast<double>(n);
  return t;
}

// Models in order of first appearance in the first method.
std::vector<std::string> models_of(const PeerComparison& c) {
  std::vector<std::string> models;
  for (const auto& m : c.methods)
    for (const auto& mm : m.metrics.models)
      if (std::find(models.begin(), models.end(), mm.model) == models.end()) models.push_back(mm.model);
  return models;
}

eval::Table metrics_table(const PeerComparison& c, bool markdown) {
  eval::Table t;
  t.header = {"Model", "Method", "Accuracy (%)", "Precision (%)", "Recall (%)", "F1-Score (%)", "Frames"};
  t.right = {false, false, true, true, true, true, true};
  for (const auto& model : models_of(c)) {
    bool first = true;
    for (const auto& m : c.methods) {
      const auto it = std::find_if(m.metrics.models.begin(), m.metrics.models.end(),
                                   [&](const ModelMetrics& mm) { return mm.model == model; });
      if (it == m.metrics.models.end()) continue;
      const std::string name = first || markdown ? model : "";
      t.rows.push_back({markdown ? eval::md_escape(name) : name, m.method, eval::percent(it->accuracy),
                        eval::percent(it->precision), eval::percent(it->recall), eval::percent(it->f1),
                        std::to_string(it->support)});
      first = false;
    }
  }
  return t;
}

eval::Table time_table(const PeerComparison& c) {
  eval::Table t;
  t.header = {"Method", "Per frame, median (ms)", "p90 (ms)", "Mean (ms)", "Training (s)"};
  t.right = {false, true, true, true, true};
  for (const auto& m : c.methods) {
    const FrameTimes f = frame_times(m.frame_seconds);
    t.rows.push_back({m.method, fmt::format("{:.3f}", f.median_ms), fmt::format("{:.3f}", f.p90_ms),
                      fmt::format("{:.3f}", f.mean_ms), fmt::format("{:.2f}", m.train_seconds)});
  }
  return t;
}

}  // namespace

std::string peers_table(const PeerComparison& c) {
  std::string s = fmt::format("{} training frames, {} test frames scored", c.train_frames, c.test_frames);
  if (c.skipped_frames) s += fmt::format(", {} left out", c.skipped_frames);
  s += "\n\n" + metrics_table(c, false).text("Evaluation metric", 2) + "\n";
  s += "Time from a loaded frame to a label, one thread:\n\n" + time_table(c).text() ;
  for (const auto& n : c.notes) s += "\nnote: " + n;
  if (!c.notes.empty()) s += "\n";
  return s;
}

std::string peers_markdown(const PeerComparison& c) {
  std::string s = fmt::format("{} training frames, {} test frames scored", c.train_frames, c.test_frames);
  if (c.skipped_frames) s += fmt::format(", {} left out", c.skipped_frames);
  s += ".\n\n" + metrics_table(c, true).markdown() + "\n";
  s += "Time from a loaded frame to a label, one thread:\n\n" + time_table(c).markdown();
  for (const auto& n : c.notes) s += "\n- " + eval::md_escape(n);
  if (!c.notes.empty()) s += "\n";
  return s;
}

std::string peers_json(const PeerComparison& c) {
  JsonWriter w;
  w.begin_object();
  w.key("dataset").value(c.dataset.generic_string());
  w.key("train_frames").value(c.train_frames);
  w.key("test_frames").value(c.test_frames);
  w.key("skipped_frames").value(c.skipped_frames);
  w.key("notes").begin_array();
  for (const auto& n : c.notes) w.value(n);
  w.end_array();
  w.key("methods").begin_object();
  for (const auto& m : c.methods) {
    const FrameTimes f = frame_times(m.frame_seconds);
    w.key(m.method).begin_object();
    w.key("frame_ms").begin_object();
    w.key("median").value(f.median_ms).key("p90").value(f.p90_ms).key("mean").value(f.mean_ms);
    w.end_object();
    w.key("train_s").value(m.train_seconds);
    w.key("models").begin_object();
    for (const auto& mm : m.metrics.models) {
      w.key(mm.model).begin_object();
      w.key("support").value(mm.support);
      w.key("accuracy").value(mm.accuracy).key("precision").value(mm.precision);
      w.key("recall").value(mm.recall).key("f1").value(mm.f1);
      w.key("labels").begin_array();
      for (const auto& l : mm.labels) w.value(l);
      w.end_array();
      w.key("confusion").begin_array();
      for (const auto& row : mm.confusion) {
        w.begin_array();
        for (auto v : row) w.value(v);
        w.end_array();
      }
      w.end_array();
      w.end_object();
    }
    w.end_object();
    w.end_object();
  }
  w.end_object();
  w.end_object();
  return w.str();
}

void write_peer_report(const std::filesystem::path& out, const PeerComparison& c, const std::string& dataset) {
  std::filesystem::create_directories(out);
  for (const auto& m : c.methods) write_predictions_csv(out / ("predictions-" + m.method + ".csv"), m.predictions);
  write_file_atomically(out / "peers.json", peers_json(c) + "\n");
  std::string md = "# cbostm and its peers\n\nDataset: `" + dataset + "`\n\n" + peers_markdown(c);
  for (const auto& m : c.methods) md += "\n## " + m.method + "\n\n```\n" + metrics_tables(m.metrics) + "```\n";
  write_file_atomically(out / "peers.md", md);
}

}  // namespace cbostm::peers
