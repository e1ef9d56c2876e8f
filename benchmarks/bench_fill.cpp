// Fill the scalp in one step (issue 13): hair::fill_document with N = 400 wisps of 10 cm on the
// default head and the three real heads of ../shared/data/heads (a head that is absent is
// reported as an error of its case). Target: <= 2 s a fill on 2 cores in Release.
//
//   build/release/benchmarks/bench_fill --benchmark_repetitions=5
//
// The head (its mesh, AABB trees and HeadVolume) is loaded and built once outside the timing:
// what is timed is the partition of the scalp and the key strands.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "hair/head/head.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_editing.h"

namespace {

struct BenchHead
{
    const char* name;
    std::string path;
    hair::LengthUnit units;
};

const BenchHead kHeads[] = {
    {"mannequin", std::string(HAIR_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0}},
    {"ict", std::string(HAIR_SHARED_HEADS) + "/ict_facekit/ict_head_skin.obj", {"cm", 1.0}},
    {"lee_perry_smith",
     std::string(HAIR_SHARED_HEADS) + "/lee_perry_smith/lee_perry_smith.obj",
     {"unitless", 4.7}},
    {"makehuman", std::string(HAIR_SHARED_HEADS) + "/makehuman/makehuman_head.obj", {"dm", 10.0}},
};

const hair::Head* head_for(const BenchHead& h)
{
    static std::map<std::string, std::unique_ptr<hair::Head>> cache;
    auto it = cache.find(h.name);
    if (it == cache.end())
    {
        if (!std::filesystem::exists(h.path))
            return nullptr;
        auto head = std::make_unique<hair::Head>(hair::Head::load(h.path, h.units));
        head->volume(); // built once, not timed
        it = cache.emplace(h.name, std::move(head)).first;
    }
    return it->second.get();
}

void BM_Fill(benchmark::State& state)
{
    const BenchHead& h = kHeads[state.range(0)];
    state.SetLabel(h.name);
    const hair::Head* head = head_for(h);
    if (!head)
    {
        state.SkipWithError((h.path + " is absent").c_str());
        return;
    }
    hair::FillOptions options;
    options.wisps = static_cast<int>(state.range(1));
    options.length_cm = 10.0;
    const hair::StyleDocument base = hair::edit::new_document(*head, "bench");
    for (auto _ : state)
    {
        hair::StyleDocument doc = base;
        hair::fill_document(doc, *head, options, hair::FillMode::ReplaceAll);
        benchmark::DoNotOptimize(doc.wisps.data());
    }
    state.counters["wisps"] = static_cast<double>(options.wisps);
    state.counters["scalp_triangles"] = static_cast<double>(head->scalp_triangles().size());
}

} // namespace

BENCHMARK(BM_Fill)
    ->ArgNames({"head", "wisps"})
    ->Args({0, 400})
    ->Args({1, 400})
    ->Args({2, 400})
    ->Args({3, 400})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
