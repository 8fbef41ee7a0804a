#pragma once
// The classical PCL peer: the Ensemble of Shape Functions (ESF, Wohlkinger & Vincze 2011) of the
// points in an object's area, classified by its nearest neighbour among the training frames.
// PCL does the descriptor (pcl::ESFEstimation) inside the library; nothing of PCL shows here.
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace cbostm::peers {

inline constexpr std::size_t esf_bins = 640;
using EsfHistogram = std::array<float, esf_bins>;

// Fewer points than this and ESF has nothing to sample: the histogram is all zero.
inline constexpr std::size_t esf_min_points = 3;

// ESF of a point set (any frame: the descriptor is invariant to rotation, translation and scale).
// Note: PCL's ESFEstimation reseeds rand() from time(nullptr) on every call, so two calls in
// different seconds may sample different point triples and differ slightly (docs/peers.md).
[[nodiscard]] EsfHistogram esf_descriptor(const std::vector<Eigen::Vector3f>& points);

enum class HistogramDistance {
  l1,          // sum |a - b|
  chi_square,  // sum (a - b)^2 / (a + b), bins empty in both skipped
};
[[nodiscard]] double histogram_distance(const EsfHistogram& a, const EsfHistogram& b, HistogramDistance d);

// Exact nearest neighbour over labelled histograms. Brute force on purpose: with tens to hundreds
// of references per object a k-d tree saves nothing, and in 640 dimensions FLANN's k-d tree is
// approximate, which would blur the comparison.
class NearestNeighbour {
 public:
  explicit NearestNeighbour(HistogramDistance distance = HistogramDistance::chi_square) : distance_(distance) {}

  void add(const EsfHistogram& h, std::string label);
  [[nodiscard]] std::size_t size() const { return labels_.size(); }

  struct Match {
    std::string label;
    double distance = 0.0;
  };
  // Ties go to the reference added first. Throws cbostm::Error when empty.
  [[nodiscard]] Match nearest(const EsfHistogram& h) const;

 private:
  HistogramDistance distance_;
  std::vector<EsfHistogram> references_;
  std::vector<std::string> labels_;
};

}  // namespace cbostm::peers
