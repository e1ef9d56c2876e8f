// Comparison figures on the default head (issue 14): the point match (precision, recall, F1 at
// the default thresholds) of 100,000 generated strands of 33 points against the same style with
// another seed, and the whole compare_hair bundle for context.
//
//   build/release/benchmarks/bench_compare --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true   (one command line)
//
// Arguments: strands, control points per key strand, samples per segment (9 and 4: 33 points a
// strand), threads, and for the point match its spacing in hundredths of a mm (0 = the strands'
// own points; 2000 = the default 0.2 cm).

#include <benchmark/benchmark.h>

#include <map>
#include <utility>
#include <tuple>

#include "bench_style.h"
#include "hair/analysis/hair_compare.h"

namespace {

// A (seed 1) and B (seed 2) of the case's style, generated once per style.
const std::pair<hair::HairStrands, hair::HairStrands>& sets(int strands, int cps, int sps)
{
    static std::map<std::tuple<int, int, int>, std::pair<hair::HairStrands, hair::HairStrands>>
        cache;
    auto [it, inserted] = cache.try_emplace({strands, cps, sps});
    if (inserted)
    {
        const hair::Head& head = bench::default_head();
        const hair::StyleDocument doc = bench::make_style(head, strands, cps, sps);
        hair::GenerationOptions gen;
        gen.override_seed = true;
        gen.seed = 1;
        hair::generate_style(doc, head, it->second.first, gen);
        gen.seed = 2;
        hair::generate_style(doc, head, it->second.second, gen);
    }
    return it->second;
}

const std::pair<hair::HairStrands, hair::HairStrands>& sets_for(const benchmark::State& state)
{
    return sets(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                static_cast<int>(state.range(2)));
}

void BM_PointMatch(benchmark::State& state)
{
    const auto& [a, b] = sets_for(state);
    hair::CompareOptions options;
    options.threads = static_cast<int>(state.range(3));
    options.point_match->spacing_cm = static_cast<double>(state.range(4)) * 1e-4;
    hair::PointMatch m;
    for (auto _ : state)
    {
        m = hair::point_match(a, b, bench::default_head().units(), options);
        benchmark::DoNotOptimize(m.scores.data());
    }
    state.counters["strands"] = static_cast<double>(a.strand_count());
    state.counters["points_a"] = static_cast<double>(m.points_a);
    state.counters["points_b"] = static_cast<double>(m.points_b);
    for (std::size_t k = 0; k < m.scores.size(); ++k)
        state.counters["f1_" + std::to_string(k)] = m.scores[k].f1;
}

// The worst case: B is A with every strand traced from tip to root, so that its points lie on A's
// but point the other way; nothing matches, and every search tests every point within 0.4 cm (in
// hair this dense, hundreds).
void BM_PointMatchReversed(benchmark::State& state)
{
    const auto& [a, unused] = sets_for(state);
    hair::HairStrands b = a;
    for (std::size_t s = 0; s < b.strand_count(); ++s)
    {
        float* p = b.points.data() + 3 * std::size_t{b.strand_offsets[s]};
        const std::size_t m = b.strand_size(s);
        for (std::size_t i = 0; i < m / 2; ++i)
            for (int k = 0; k < 3; ++k)
                std::swap(p[3 * i + k], p[3 * (m - 1 - i) + k]);
    }
    hair::CompareOptions options;
    options.threads = static_cast<int>(state.range(3));
    options.point_match->spacing_cm = static_cast<double>(state.range(4)) * 1e-4;
    hair::PointMatch m;
    for (auto _ : state)
    {
        m = hair::point_match(a, b, bench::default_head().units(), options);
        benchmark::DoNotOptimize(m.scores.data());
    }
    state.counters["points_a"] = static_cast<double>(m.points_a);
    state.counters["f1_2"] = m.scores[2].f1;
}

void BM_CompareHair(benchmark::State& state)
{
    const auto& [a, b] = sets_for(state);
    hair::CompareOptions options;
    options.threads = static_cast<int>(state.range(3));
    if (state.range(4) == 0)
        options.point_match.reset();
    hair::HairComparison c;
    for (auto _ : state)
    {
        c = hair::compare_hair(a, b, bench::default_head(), options);
        benchmark::DoNotOptimize(c.distances.hausdorff);
    }
    state.counters["strands"] = static_cast<double>(a.strand_count());
}

} // namespace

BENCHMARK(BM_PointMatch)
    ->ArgNames({"strands", "cps", "sps", "threads", "spacing"})
    ->Args({100000, 9, 4, 1, 2000})
    ->Args({100000, 9, 4, 2, 2000})
    ->Args({100000, 9, 4, 2, 0})
    ->Args({100000, 9, 4, 2, 1000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_PointMatchReversed)
    ->ArgNames({"strands", "cps", "sps", "threads", "spacing"})
    ->Args({100000, 9, 4, 2, 2000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_CompareHair)
    ->ArgNames({"strands", "cps", "sps", "threads", "point_match"})
    ->Args({100000, 9, 4, 2, 0})
    ->Args({100000, 9, 4, 2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
