#include <cbostm/peers/esf.hpp>

#include <cbostm/core/error.hpp>

#include <pcl/features/esf.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

namespace cbostm::peers {

EsfHistogram esf_descriptor(const std::vector<Eigen::Vector3f>& points) {
  EsfHistogram out{};
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points)
    if (p.allFinite()) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  if (cloud->size() < esf_min_points) return out;  // ESF would divide by zero and index rand() % 0
  pcl::ESFEstimation<pcl::PointXYZ, pcl::ESFSignature640> esf;
  esf.setInputCloud(cloud);
  pcl::PointCloud<pcl::ESFSignature640> signature;
  esf.compute(signature);
  if (signature.size() != 1) throw Error("pcl::ESFEstimation returned no descriptor");
  for (std::size_t i = 0; i < esf_bins; ++i) out[i] = signature[0].histogram[i];
  return out;
}

double histogram_distance(const EsfHistogram& a, const EsfHistogram& b, HistogramDistance d) {
  double sum = 0.0;
  for (std::size_t i = 0; i < esf_bins; ++i) {
    const double x = a[i];
    const double y = b[i];
    if (d == HistogramDistance::l1) {
      sum += std::abs(x - y);
    } else if (x + y > 0.0) {
      sum += (x - y) * (x - y) / (x + y);
    }
  }
  return sum;
}

void NearestNeighbour::add(const EsfHistogram& h, std::string label) {
  references_.push_back(h);
  labels_.push_back(std::move(label));
}

NearestNeighbour::Match NearestNeighbour::nearest(const EsfHistogram& h) const {
  if (references_.empty()) throw Error("ESF nearest neighbour: no training frames");
  Match best{labels_.front(), std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < references_.size(); ++i) {
    const double dist = histogram_distance(h, references_[i], distance_);
    if (dist < best.distance) best = {labels_[i], dist};
  }
  return best;
}

}  // namespace cbostm::peers
