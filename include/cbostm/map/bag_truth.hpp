#pragma once
// The truth of a rosbag's messages, so that a patrol over a bag is scored as one over labelled
// frames is (`cboscan map export --format csv` then `cboscan metrics`). X.bag.truth.yaml beside
// X.bag, a list of spans, each message stamped inside one taking its object and label:
//   - { from: 1765541080.0, to: 1765541140.0, object: door_101, label: closed }
//   - { stamp: 1765541200.25, object: extinguisher_301, label: missing }   (one message, within 1 ms)
// Schema: docs/file-formats.md, "The truth of a bag".
#include <filesystem>
#include <string>
#include <vector>

namespace cbostm {

struct BagTruth {
  struct Span {
    double from = 0, to = 0;  // [s since the Unix epoch], inclusive
    std::string object, label;
    int line = 0;
  };
  std::vector<Span> spans;

  // The span a message stamped `stamp` lies in (the first, if several); null if none.
  [[nodiscard]] const Span* at(double stamp) const;
};

// X.bag.truth.yaml beside X.bag.
[[nodiscard]] std::filesystem::path bag_truth_path(const std::filesystem::path& bag);

// The bag's truth; empty when it has no truth file. Throws cbostm::Error naming the file, line and
// key for a malformed one (not a list, a span without object or label, to before from).
[[nodiscard]] BagTruth read_bag_truth(const std::filesystem::path& bag);

}  // namespace cbostm
