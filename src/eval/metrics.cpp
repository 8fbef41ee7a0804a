// Confusion matrix and the figures of eq. 5.1-5.5 of the dissertation, per label and per model.
#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>
#include <cbostm/match/site.hpp>

#include <algorithm>
#include <map>
#include <unordered_map>

namespace cbostm {
namespace {

// Labels and counts of one model while the predictions are read.
struct Tally {
  std::string model;
  std::vector<std::string> labels;
  std::unordered_map<std::string, std::size_t> index;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (truth, predicted) per observation

  std::size_t label_index(const std::string& label) {
    auto [it, inserted] = index.try_emplace(label, labels.size());
    if (inserted) labels.push_back(label);
    return it->second;
  }
};

// 0/0 is reported as 0 (as scikit-learn's zero_division=0) and named so nobody mistakes it for a
// measured zero.
double ratio(std::size_t num, std::size_t den, const std::string& what, MetricsReport& report) {
  if (den == 0) {
    report.warnings.push_back(what);
    return 0.0;
  }
  return static_cast<double>(num) / static_cast<double>(den);
}

ModelMetrics finish(const Tally& t, MetricsReport& report) {
  ModelMetrics m;
  m.model = t.model;
  m.labels = t.labels;
  const std::size_t k = t.labels.size();
  m.confusion.assign(k, std::vector<std::size_t>(k, 0));
  for (auto [truth, predicted] : t.pairs) ++m.confusion[truth][predicted];
  m.support = t.pairs.size();

  std::size_t correct = 0;
  for (std::size_t i = 0; i < k; ++i) correct += m.confusion[i][i];
  m.accuracy = static_cast<double>(correct) / static_cast<double>(m.support);

  for (std::size_t i = 0; i < k; ++i) {
    std::size_t row = 0, col = 0;
    for (std::size_t j = 0; j < k; ++j) {
      row += m.confusion[i][j];
      col += m.confusion[j][i];
    }
    const std::size_t tp = m.confusion[i][i];
    const std::size_t fn = row - tp, fp = col - tp;
    const std::size_t tn = m.support - tp - fn - fp;
    const std::string who = m.model + ": label " + m.labels[i] + ": ";

    LabelMetrics l;
    l.label = m.labels[i];
    l.support = row;
    l.accuracy = static_cast<double>(tp + tn) / static_cast<double>(m.support);
    if (tp + fp + fn == 0) {
      // A listed label that never occurs: all three are 0/0, said once.
      report.warnings.push_back(
          who + "never occurs (no true examples, never predicted): precision, recall and F1 are 0/0, reported as 0");
    } else {
      l.precision = ratio(tp, tp + fp, who + "precision is 0/0 (never predicted), reported as 0", report);
      l.recall = ratio(tp, tp + fn, who + "recall is 0/0 (no true examples), reported as 0", report);
      // With precision and recall both 0 the harmonic mean is 0, as 2TP / (2TP + FP + FN) says;
      // that is no 0/0 once the label occurs at all.
      if (l.precision + l.recall > 0) l.f1 = 2 * l.precision * l.recall / (l.precision + l.recall);
    }
    m.precision += l.precision;
    m.recall += l.recall;
    m.f1 += l.f1;
    m.per_label.push_back(std::move(l));
  }
  // Unweighted means over the labels, each label counting once whatever its support.
  if (k > 0) {
    m.precision /= static_cast<double>(k);
    m.recall /= static_cast<double>(k);
    m.f1 /= static_cast<double>(k);
  }
  return m;
}

}  // namespace

MetricsReport compute_metrics(const std::vector<Prediction>& predictions,
                              const std::map<std::string, std::vector<std::string>>& label_order,
                              std::size_t max_labels) {
  std::vector<Tally> tallies;
  std::unordered_map<std::string, std::size_t> model_index;
  for (std::size_t n = 0; n < predictions.size(); ++n) {
    const Prediction& p = predictions[n];
    const char* empty = p.model.empty()       ? "model"
                        : p.truth.empty()     ? "truth"
                        : p.predicted.empty() ? "predicted"
                                              : nullptr;
    if (empty != nullptr) {
      throw Error("prediction " + std::to_string(n + 1) + (p.file.empty() ? "" : " (" + p.file + ")") +
                  ": empty " + empty);
    }
    auto [it, inserted] = model_index.try_emplace(p.model, tallies.size());
    if (inserted) {
      Tally t;
      t.model = p.model;
      if (auto order = label_order.find(p.model); order != label_order.end()) {
        for (const auto& label : order->second) t.label_index(label);
      }
      tallies.push_back(std::move(t));
    }
    Tally& t = tallies[it->second];
    const std::size_t truth = t.label_index(p.truth);
    const std::size_t predicted = t.label_index(p.predicted);
    if (t.labels.size() > max_labels)
      throw Error("prediction " + std::to_string(n + 1) + (p.file.empty() ? "" : " (" + p.file + ")") + ": model '" +
                  p.model + "' has more than " + std::to_string(max_labels) +
                  " distinct labels; its confusion matrix grows with their square");
    t.pairs.emplace_back(truth, predicted);
  }

  MetricsReport report;
  for (const Tally& t : tallies) report.models.push_back(finish(t, report));

  std::map<std::string, std::vector<Prediction>> by_robot;
  for (const Prediction& p : predictions)
    if (!p.robot.empty()) by_robot[p.robot].push_back(p);
  if (by_robot.size() >= 2) {
    for (auto& [robot, mine] : by_robot) {
      for (Prediction& p : mine) p.robot.clear();  // one level: no robots within a robot
      // Its warnings are left out: a label one robot never saw is no finding.
      MetricsReport alone = compute_metrics(mine, label_order, max_labels);
      RobotMetrics r{robot, {}};
      for (const ModelMetrics& whole : report.models)
        for (ModelMetrics& m : alone.models)
          if (m.model == whole.model) r.models.push_back(std::move(m));
      report.robots.push_back(std::move(r));
    }
  }
  return report;
}

std::map<std::string, std::vector<std::string>> site_label_order(const Site& site) {
  std::map<std::string, std::vector<std::string>> order;
  for (const ObjectSpec& object : site.objects) {
    auto& labels = order[object.model];
    for (const auto& label : object.labels) {
      if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
    }
  }
  return order;
}

}  // namespace cbostm
