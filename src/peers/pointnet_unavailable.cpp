// PointNetClassifier when cbostm was configured without libtorch: it says so and does nothing else.
#include <cbostm/peers/pointnet.hpp>

#include <cbostm/core/error.hpp>

namespace cbostm::peers {

struct PointNetClassifier::Impl {
  std::vector<std::string> labels;
};

bool pointnet_available() { return false; }

PointNetClassifier::PointNetClassifier(std::vector<std::string>, const PointNetOptions&) {
  throw Error("PointNet: this cbostm was built without libtorch (install libtorch-dev, e.g. with "
              "tools/install-deps.sh --with-peers, and configure with -DCBOSTM_POINTNET=ON)");
}
PointNetClassifier::~PointNetClassifier() = default;
PointNetClassifier::PointNetClassifier(PointNetClassifier&&) noexcept = default;
PointNetClassifier& PointNetClassifier::operator=(PointNetClassifier&&) noexcept = default;

PointNetClassifier::TrainReport PointNetClassifier::train(const std::vector<std::vector<Eigen::Vector3f>>&,
                                                          const std::vector<std::size_t>&) {
  return {};
}
std::size_t PointNetClassifier::predict(const std::vector<Eigen::Vector3f>&) const { return 0; }
const std::vector<std::string>& PointNetClassifier::labels() const { return impl_->labels; }

}  // namespace cbostm::peers
