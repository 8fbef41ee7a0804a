#include <cbostm/map/bag_truth.hpp>

#include "match/yaml_util.hpp"

#include <fmt/core.h>

#include <system_error>

namespace cbostm {

namespace {
constexpr double kStampTolerance = 1e-3;  // [s] a `stamp:` span: bag stamps are printed to the ms
}  // namespace

const BagTruth::Span* BagTruth::at(double stamp) const {
  for (const Span& s : spans)
    if (stamp >= s.from && stamp <= s.to) return &s;
  return nullptr;
}

std::filesystem::path bag_truth_path(const std::filesystem::path& bag) {
  std::filesystem::path p = bag;
  p += ".truth.yaml";
  return p;
}

BagTruth read_bag_truth(const std::filesystem::path& bag) {
  BagTruth truth;
  const std::filesystem::path file = bag_truth_path(bag);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return truth;
  const YAML::Node root = yaml::load_file(file);
  const yaml::Reader r(file);
  if (root.IsNull()) return truth;
  if (!root.IsSequence()) r.fail(root, "truth", "expected a list of { from, to, object, label } spans");
  for (const YAML::Node& item : root) {
    BagTruth::Span s;
    s.line = r.line(item);
    if (item["stamp"].IsDefined()) {
      r.expect_map(item, "span", {"stamp", "object", "label"});
      const double t = r.number(item, "stamp");
      s.from = t - kStampTolerance;
      s.to = t + kStampTolerance;
    } else {
      r.expect_map(item, "span", {"from", "to", "object", "label"});
      s.from = r.number(item, "from");
      s.to = r.number(item, "to");
      if (s.to < s.from) r.fail(item, "to", fmt::format("{} is before from {}", s.to, s.from));
    }
    s.object = r.string(item, "object");
    s.label = r.string(item, "label");
    truth.spans.push_back(std::move(s));
  }
  return truth;
}

}  // namespace cbostm
