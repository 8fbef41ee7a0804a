// cboscan peers: cbostm against ESF + nearest neighbour and PointNet on one train/test split.
#include "commands.hpp"
#include "progress.hpp"

#include <cbostm/eval/metrics.hpp>
#include <cbostm/peers/compare.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <optional>

namespace cboscan {
namespace {

struct PeersOptions {
  std::string dataset;
  std::string out;
  bool json = false;
  bool no_pointnet = false;
  bool keep_untrained = false;
  std::string esf_distance = "chi-square";
  bool quiet = false;
  cbostm::peers::PointNetOptions pointnet;
};

void run(const PeersOptions& o) {
  cbostm::peers::PeerOptions p;
  p.pointnet = !o.no_pointnet;
  p.pointnet_options = o.pointnet;
  p.esf_distance = o.esf_distance == "l1" ? cbostm::peers::HistogramDistance::l1
                                          : cbostm::peers::HistogramDistance::chi_square;
  p.skip_untrained_labels = !o.keep_untrained;
  if (!o.quiet) p.log = [](const std::string& s) { fmt::print(stderr, "cboscan peers: {}\n", s); };
  std::optional<ProgressBar> bar;
  p.progress = progress_bars(bar, o.quiet);
  const auto c = cbostm::peers::compare_peers(o.dataset, p);
  if (o.json) {
    fmt::print("{}\n", cbostm::peers::peers_json(c));
  } else {
    fmt::print("{}", cbostm::peers::peers_table(c));
  }
  if (o.out.empty()) return;
  const std::filesystem::path out = o.out;
  cbostm::peers::write_peer_report(out, c, o.dataset);
  if (!o.json) fmt::print("\nwrote {}/peers.md, peers.json, predictions-<method>.csv\n", out.string());
}

}  // namespace

void add_peers_command(CLI::App& app) {
  auto opts = std::make_shared<PeersOptions>();
  CLI::App* cmd = app.add_subcommand(
      "peers", "Score cbostm, ESF + nearest neighbour and PointNet on DATASET's train/test split, side by side");
  cmd->add_option("dataset", opts->dataset, "Dataset folder (site.yaml, train/, test/)")->required();
  cmd->add_option("--out", opts->out, "Write peers.md, peers.json and predictions-<method>.csv here");
  cmd->add_flag("--json", opts->json, "Print the comparison as JSON");
  cmd->add_flag("--no-pointnet", opts->no_pointnet, "Leave PointNet out (it trains for minutes on a CPU)");
  cmd->add_flag("--keep-untrained", opts->keep_untrained,
                "Score test labels that have no training frame too (the peers can only get them wrong)");
  cmd->add_option("--esf-distance", opts->esf_distance, "Histogram distance of the ESF peer")
      ->check(CLI::IsMember({"chi-square", "l1"}))
      ->capture_default_str();
  cmd->add_option("--epochs", opts->pointnet.epochs, "PointNet training epochs")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--points", opts->pointnet.points, "PointNet points per crop")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--batch", opts->pointnet.batch_size, "PointNet batch size")->capture_default_str()->check(CLI::Range(2, 4096));
  cmd->add_option("--seed", opts->pointnet.seed, "PointNet seed (weights, shuffling, sampling)")->capture_default_str();
  cmd->add_option("--threads", opts->pointnet.threads, "PointNet threads (1 = reproducible)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", opts->quiet, "No progress lines on stderr");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace cboscan
