// Matching one signature against 10, 100 and 1,000 templates of a 7x5x10 grid (classify_signature:
// XOR/AND/OR + popcount per template), for both scorings. The templates are one real-looking
// signature with random bits flipped, spread over four labels. And what runs once per load of the
// templates: `score: auto`'s choice (choose_scoring: leave-one-out under three scores) and the
// `auto` reject threshold.
#include <cbostm/match/classifier.hpp>
#include "match/scoring_choice.hpp"
#include <cbostm/match/site.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

namespace {

struct Templates {
  cbostm::ObjectSpec object;
  std::vector<cbostm::Template> store;
  std::vector<const cbostm::Template*> pointers;
  cbostm::Signature query;
};

Templates make_templates(std::size_t n, cbostm::Scoring scoring) {
  Templates t;
  t.object.id = "door_101";
  t.object.model = "door";
  t.object.labels = {"closed", "open_45", "open_90", "half"};
  t.object.scoring = scoring;
  const std::size_t cells = t.object.grid.cells();
  std::mt19937_64 rng(42);
  std::bernoulli_distribution occupied(0.25);
  std::bernoulli_distribution flip(0.05);
  cbostm::Signature base(cells);
  for (std::size_t i = 0; i < cells; ++i) base.set(i, occupied(rng));
  t.store.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& tpl = t.store[k];
    tpl.object_id = t.object.id;
    tpl.label = t.object.labels[k % t.object.labels.size()];
    tpl.bits = base;
    for (std::size_t i = 0; i < cells; ++i)
      if (flip(rng)) tpl.bits.set(i, !tpl.bits.test(i));
  }
  for (const auto& tpl : t.store) t.pointers.push_back(&tpl);
  t.query = base;
  for (std::size_t i = 0; i < cells; ++i)
    if (flip(rng)) t.query.set(i, !t.query.test(i));
  return t;
}

void BM_match(benchmark::State& state, cbostm::Scoring scoring) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Templates t = make_templates(n, scoring);
  for (auto _ : state) {
    auto c = cbostm::classify_signature(t.query, 100, t.object, t.pointers, 0.0);
    benchmark::DoNotOptimize(c.score);
  }
  state.counters["templates"] = static_cast<double>(n);
  // Seconds per template (printed with an SI prefix, e.g. 5.1n = 5.1 ns).
  state.counters["per_template"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// match_score alone, the inner step, per template.
void BM_match_score(benchmark::State& state, cbostm::Scoring scoring) {
  const Templates t = make_templates(1, scoring);
  for (auto _ : state) {
    double s = cbostm::match_score(t.query, t.store.front().bits, scoring);
    benchmark::DoNotOptimize(s);
  }
}

BENCHMARK_CAPTURE(BM_match, agreement, cbostm::Scoring::agreement)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_match, jaccard, cbostm::Scoring::jaccard)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
// Once per template load (and per reload in a patrol): O(n^2) matches under three scores, plus n
// weight learnings for the discriminative one.
void BM_choose_scoring(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Templates t = make_templates(n, cbostm::Scoring::automatic);
  for (auto _ : state) {
    auto c = cbostm::choose_scoring(t.object, t.pointers);
    benchmark::DoNotOptimize(c.right);
  }
  state.counters["templates"] = static_cast<double>(n);
}
BENCHMARK(BM_choose_scoring)->Arg(20)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

// The `auto` reject threshold, once per template load: same-label leave-one-out, O(n^2 / labels)
// matches, times nine when the templates carry their shifted reads (range(1) = 1).
void BM_auto_threshold(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Templates t = make_templates(n, cbostm::Scoring::agreement);
  t.object.reject_below.kind = cbostm::RejectRule::Kind::automatic;
  if (state.range(1) != 0) {
    std::mt19937_64 rng(7);
    std::bernoulli_distribution flip(0.03);
    for (auto& tpl : t.store)
      for (std::size_t k = 1; k < cbostm::search_shifts().size(); ++k) {
        cbostm::Signature s = tpl.bits;
        for (std::size_t i = 0; i < s.size(); ++i)
          if (flip(rng)) s.set(i, !s.test(i));
        tpl.shifted.push_back(s);
      }
  }
  for (auto _ : state) {
    const cbostm::ObjectMatcher m(t.object, t.pointers);
    benchmark::DoNotOptimize(m.thresholds().front());
  }
  state.counters["templates"] = static_cast<double>(n);
}
BENCHMARK(BM_auto_threshold)->ArgsProduct({{20, 100, 1000}, {0, 1}})->ArgNames({"n", "shifted"})->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_match_score, agreement, cbostm::Scoring::agreement);
BENCHMARK_CAPTURE(BM_match_score, jaccard, cbostm::Scoring::jaccard);

}  // namespace

BENCHMARK_MAIN();
