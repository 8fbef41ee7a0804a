// PointNet classification on libtorch (CPU): Qi, Su, Mo, Guibas, "PointNet: Deep Learning on Point
// Sets for 3D Classification and Segmentation", CVPR 2017, fig. 2 without the T-Nets.
#include <cbostm/peers/pointnet.hpp>

#include <cbostm/core/error.hpp>

#include <torch/torch.h>

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <numeric>

namespace cbostm::peers {
namespace {

// A shared MLP layer: the same perceptron on every point, as a 1x1 convolution over [B, C, N].
void add_shared_layer(torch::nn::Sequential& seq, std::int64_t in, std::int64_t out) {
  seq->push_back(torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, 1)));
  seq->push_back(torch::nn::BatchNorm1d(out));
  seq->push_back(torch::nn::ReLU());
}

struct NetImpl : torch::nn::Module {
  torch::nn::Sequential features{nullptr};
  torch::nn::Sequential head{nullptr};

  NetImpl(std::int64_t classes, double dropout) {
    torch::nn::Sequential mlp;
    const std::int64_t widths[] = {3, 64, 64, 64, 128, 1024};
    for (std::size_t i = 0; i + 1 < std::size(widths); ++i) add_shared_layer(mlp, widths[i], widths[i + 1]);
    features = register_module("features", mlp);
    head = register_module(
        "head", torch::nn::Sequential(torch::nn::Linear(1024, 512), torch::nn::BatchNorm1d(512), torch::nn::ReLU(),
                                      torch::nn::Linear(512, 256), torch::nn::BatchNorm1d(256), torch::nn::ReLU(),
                                      torch::nn::Dropout(dropout), torch::nn::Linear(256, classes)));
  }
  // x: [B, 3, N] -> logits [B, classes]. Max pooling makes it blind to the order of the points.
  torch::Tensor forward(const torch::Tensor& x) {
    const torch::Tensor global = std::get<0>(features->forward(x).max(2));
    return head->forward(global);
  }
};
TORCH_MODULE(Net);

// [B, 3, N] from B crops sampled to n points each.
torch::Tensor batch_tensor(const std::vector<std::vector<Eigen::Vector3f>>& sampled, std::size_t n) {
  torch::Tensor t = torch::empty({static_cast<std::int64_t>(sampled.size()), 3, static_cast<std::int64_t>(n)});
  auto a = t.accessor<float, 3>();
  for (std::size_t b = 0; b < sampled.size(); ++b)
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) a[static_cast<long>(b)][c][static_cast<long>(i)] = sampled[b][i][c];
  return t;
}

// Restores libtorch's thread count when training or prediction is done.
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : previous_(torch::get_num_threads()) { torch::set_num_threads(std::max(1, threads)); }
  ~ThreadScope() { torch::set_num_threads(previous_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

}  // namespace

struct PointNetClassifier::Impl {
  std::vector<std::string> labels;
  PointNetOptions options;
  Net net{nullptr};
};

bool pointnet_available() { return true; }

PointNetClassifier::PointNetClassifier(std::vector<std::string> labels, const PointNetOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (labels.size() < 2) throw Error(fmt::format("PointNet: needs at least two labels, got {}", labels.size()));
  if (options.points < 1 || options.epochs < 1 || options.batch_size < 2 || options.learning_rate <= 0.0 ||
      options.dropout < 0.0 || options.dropout >= 1.0)
    throw Error(fmt::format("PointNet: bad options (points {}, epochs {}, batch {}, learning rate {}, dropout {})",
                            options.points, options.epochs, options.batch_size, options.learning_rate, options.dropout));
  impl_->labels = std::move(labels);
  impl_->options = options;
}
PointNetClassifier::~PointNetClassifier() = default;
PointNetClassifier::PointNetClassifier(PointNetClassifier&&) noexcept = default;
PointNetClassifier& PointNetClassifier::operator=(PointNetClassifier&&) noexcept = default;

const std::vector<std::string>& PointNetClassifier::labels() const { return impl_->labels; }

PointNetClassifier::TrainReport PointNetClassifier::train(const std::vector<std::vector<Eigen::Vector3f>>& crops,
                                                          const std::vector<std::size_t>& labels) {
  if (crops.size() != labels.size() || crops.size() < 2)
    throw Error(fmt::format("PointNet: {} crops and {} labels; need the same number, at least two", crops.size(),
                            labels.size()));
  for (std::size_t l : labels)
    if (l >= impl_->labels.size()) throw Error(fmt::format("PointNet: label index {} out of range", l));
  const auto start = std::chrono::steady_clock::now();
  const PointNetOptions& o = impl_->options;
  const ThreadScope threads(o.threads);
  torch::manual_seed(o.seed);
  impl_->net = Net(static_cast<std::int64_t>(impl_->labels.size()), o.dropout);
  Net& net = impl_->net;
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  std::mt19937_64 rng(o.seed);
  const auto n = static_cast<std::size_t>(o.points);
  const auto batch = static_cast<std::size_t>(o.batch_size);

  TrainReport report;
  std::vector<std::size_t> order(crops.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    net->train();
    std::shuffle(order.begin(), order.end(), rng);
    double loss_sum = 0.0;
    std::size_t seen = 0;
    for (std::size_t b0 = 0; b0 < order.size(); b0 += batch) {
      std::size_t b1 = std::min(order.size(), b0 + batch);
      if (b1 - b0 < 2) b0 = b1 - 2;  // batch norm needs two samples: take the last one with its neighbour
      std::vector<std::vector<Eigen::Vector3f>> sampled;
      std::vector<std::int64_t> target;
      for (std::size_t k = b0; k < b1; ++k) {
        sampled.push_back(sample_points(crops[order[k]], n, rng));
        target.push_back(static_cast<std::int64_t>(labels[order[k]]));
      }
      const torch::Tensor logits = net->forward(batch_tensor(sampled, n));
      const torch::Tensor loss = torch::nn::functional::cross_entropy(logits, torch::tensor(target));
      adam.zero_grad();
      loss.backward();
      adam.step();
      loss_sum += loss.item<double>() * static_cast<double>(b1 - b0);
      seen += b1 - b0;
    }
    report.epoch_loss.push_back(loss_sum / static_cast<double>(seen));
  }
  std::size_t right = 0;
  for (std::size_t i = 0; i < crops.size(); ++i) right += predict(crops[i]) == labels[i] ? 1 : 0;
  report.train_accuracy = static_cast<double>(right) / static_cast<double>(crops.size());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::size_t PointNetClassifier::predict(const std::vector<Eigen::Vector3f>& crop) const {
  if (!impl_->net) throw Error("PointNet: predict before train");
  const ThreadScope threads(impl_->options.threads);
  const torch::NoGradGuard no_grad;
  impl_->net->eval();
  std::mt19937_64 rng(impl_->options.seed);
  const auto n = static_cast<std::size_t>(impl_->options.points);
  const torch::Tensor logits = impl_->net->forward(batch_tensor({sample_points(crop, n, rng)}, n));
  return static_cast<std::size_t>(logits.argmax(1).item<std::int64_t>());
}

}  // namespace cbostm::peers
