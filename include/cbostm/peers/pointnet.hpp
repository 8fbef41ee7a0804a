#pragma once
// The deep-learning peer: PointNet classification (Qi et al., CVPR 2017), the seed's own baseline
// (its section 5.2), on the points of an object's area. Built on libtorch (CPU) when cbostm was
// configured with it; otherwise pointnet_available() is false and PointNetClassifier throws.
//
// Architecture as in the paper, without the optional T-Nets: a shared MLP 64-64-64-128-1024 over
// the points (1x1 convolutions, batch norm, ReLU), max pooling to one 1024 feature, then fully
// connected 512-256-k with batch norm, ReLU and dropout before the last layer.
#include <cbostm/core/area.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace cbostm::peers {

struct PointNetOptions {
  int points = 1024;            // sampled per crop, for training and prediction
  int epochs = 80;              // fixed number of passes over the training set
  int batch_size = 16;
  double learning_rate = 1e-3;  // Adam
  double dropout = 0.3;         // before the last layer (keep ratio 0.7, as in the paper)
  std::uint64_t seed = 1;       // weights, shuffling, dropout and point sampling follow from it
  int threads = 1;              // intra-op threads; 1 keeps training bit-for-bit reproducible
};

// True when this build of cbostm has libtorch.
[[nodiscard]] bool pointnet_available();

// The points of a crop (world frame) in the area's own frame, scaled so the box is [-1, 1]^3.
[[nodiscard]] std::vector<Eigen::Vector3f> normalise_to_area(const std::vector<Eigen::Vector3f>& points_W,
                                                             const AreaBox& area);

// n of `points`: without replacement when there are at least n, else all of them and the rest
// drawn with replacement; n copies of the origin for an empty crop.
[[nodiscard]] std::vector<Eigen::Vector3f> sample_points(const std::vector<Eigen::Vector3f>& points, std::size_t n,
                                                         std::mt19937_64& rng);

class PointNetClassifier {
 public:
  // `labels` are the classes, in report order. Throws cbostm::Error without libtorch.
  explicit PointNetClassifier(std::vector<std::string> labels, const PointNetOptions& options = {});
  ~PointNetClassifier();
  PointNetClassifier(PointNetClassifier&&) noexcept;
  PointNetClassifier& operator=(PointNetClassifier&&) noexcept;

  struct TrainReport {
    std::vector<double> epoch_loss;  // mean cross-entropy per epoch
    double train_accuracy = 0.0;     // on the training crops after the last epoch, in [0, 1]
    double seconds = 0.0;
  };
  // Trains from fresh weights. crops[i] are normalised points (normalise_to_area) of one frame,
  // labels[i] the index of its label; the points are resampled every epoch.
  TrainReport train(const std::vector<std::vector<Eigen::Vector3f>>& crops, const std::vector<std::size_t>& labels);

  // Index into labels() of the most likely class of one normalised crop (sampled with the seed).
  [[nodiscard]] std::size_t predict(const std::vector<Eigen::Vector3f>& crop) const;
  [[nodiscard]] const std::vector<std::string>& labels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbostm::peers
