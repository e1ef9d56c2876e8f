// Fitting wisps to captured hair (issue 14): hair::fit_style of 100,000 reference strands of 32
// points into 256 wisps on the default head. Target: <= 10 s on 2 cores in Release.
//
//   build/release/benchmarks/bench_fit --benchmark_repetitions=5
//
// The reference is made once, outside the timing: a fill of the default head with 256 wisps of
// 10 cm (hair::fill_document), its density set for 100,000 strands over the scalp, generated and
// each strand resampled at 32 points (equal arc lengths). The head's AABB trees are built before
// the timing as well; what is timed is everything fit_style does.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "hair/analysis/hair_compare.h"
#include "hair/fit/style_fit.h"
#include "hair/generation/wisp_generator.h"
#include "hair/head/head.h"
#include "hair/io/hair_transform.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_editing.h"

namespace {

constexpr std::size_t kStrands = 100000;
constexpr int kPoints = 32;

const hair::Head& head()
{
    static const hair::Head h =
        hair::Head::load(std::string(HAIR_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0});
    return h;
}

// The reference: 100,000 strands of 32 points (a few more or fewer strands, as the generator's
// counts round).
const hair::HairStrands& reference()
{
    static const hair::HairStrands r = [] {
        const hair::Head& h = head();
        hair::StyleDocument doc = hair::edit::new_document(h, "bench");
        doc.defaults.params.density = static_cast<double>(kStrands) / h.scalp_area_cm2();
        hair::FillOptions fill;
        fill.wisps = 256;
        fill.length_cm = 10.0;
        hair::fill_document(doc, h, fill, hair::FillMode::ReplaceAll);
        hair::HairStrands generated;
        hair::generate_style(doc, h, generated);
        const hair::ResampledStrands s = hair::resample_strands(generated, kPoints);
        hair::HairStrands out;
        out.points.resize(s.coordinates.size());
        for (std::size_t i = 0; i < s.coordinates.size(); ++i)
            out.points[i] = static_cast<float>(s.coordinates[i]);
        for (std::size_t k = 0; k <= s.strand_count(); ++k)
            out.strand_offsets.push_back(static_cast<std::uint32_t>(k * kPoints));
        hair::compute_strand_lengths(out);
        return out;
    }();
    return r;
}

void BM_FitStyle(benchmark::State& state)
{
    const hair::Head& h = head();
    const hair::HairStrands& r = reference();
    h.closest_scalp_point(h.mesh().positions[0]); // AABB trees built, not timed
    hair::FitOptions options;
    options.wisps = static_cast<int>(state.range(0));
    hair::FitReport report;
    for (auto _ : state)
    {
        hair::StyleFit fit = hair::fit_style(r, h, options);
        benchmark::DoNotOptimize(fit.document.wisps.data());
        report = std::move(fit.report);
    }
    state.counters["strands"] = static_cast<double>(r.strand_count());
    state.counters["points_per_strand"] = kPoints;
    state.counters["wisps"] = static_cast<double>(report.wisps.size());
    state.counters["key_rms_mean_cm"] = report.key_rms_mean_cm;
    state.counters["key_rms_max_cm"] = report.key_rms_max_cm;
}

} // namespace

BENCHMARK(BM_FitStyle)->ArgNames({"wisps"})->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
