// Fill the scalp in one step (issue 13): hair::fill_document with N = 400 wisps of 10 cm on the
// default head and the three real heads of ../shared/data/heads (a head that is absent is
// reported as an error of its case), and on the two coarse ones with their scalps refined as
// `hairgen fill --refine-scalp auto` does (refined = 1). Target: <= 2 s a fill on 2 cores in
// Release. BM_RefineScalp times that refinement and the refined head's construction.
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
#include "hair/head/scalp_refine.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/brushes.h"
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

// The head refined for 400 wisps (scalp_refine_levels_for), as hairgen fill --refine-scalp auto.
hair::Head refined(const hair::Head& head)
{
    const int levels = hair::scalp_refine_levels_for(head.scalp_triangles().size(), 400);
    hair::RefinedScalp r = hair::refine_scalp(head.mesh(), head.scalp_triangles(), levels);
    return hair::Head(std::move(r.mesh), head.units(), std::move(r.scalp));
}

const hair::Head* head_for(const BenchHead& h, bool refine = false)
{
    static std::map<std::string, std::unique_ptr<hair::Head>> cache;
    const std::string key = std::string(h.name) + (refine ? " refined" : "");
    auto it = cache.find(key);
    if (it == cache.end())
    {
        if (!std::filesystem::exists(h.path))
            return nullptr;
        auto head = std::make_unique<hair::Head>(hair::Head::load(h.path, h.units));
        if (refine)
            head = std::make_unique<hair::Head>(refined(*head));
        head->volume(); // built once, not timed
        it = cache.emplace(key, std::move(head)).first;
    }
    return it->second.get();
}

void BM_Fill(benchmark::State& state)
{
    const BenchHead& h = kHeads[state.range(0)];
    const bool refine = state.range(2) != 0;
    state.SetLabel(std::string(h.name) + (refine ? " refined" : ""));
    const hair::Head* head = head_for(h, refine);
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

void BM_RefineScalp(benchmark::State& state)
{
    const BenchHead& h = kHeads[state.range(0)];
    state.SetLabel(h.name);
    const hair::Head* head = head_for(h);
    if (!head)
    {
        state.SkipWithError((h.path + " is absent").c_str());
        return;
    }
    std::size_t triangles = 0;
    for (auto _ : state)
    {
        const hair::Head fine = refined(*head);
        triangles = fine.scalp_triangles().size();
        benchmark::DoNotOptimize(triangles);
    }
    state.counters["scalp_triangles"] = static_cast<double>(triangles);
}

// One step of a comb stroke (hair::edit::brush_step, 10 px of cursor motion, radius 60 px,
// strength 0.5) across the crown of a 400-wisp fill of the default head seen from above at 20 px
// a cm, the moved control points kept 0.1 cm out of the head; then, as the application does on
// release, the touched wisps' strands generated in full (head collision on, as in new styles).
void BM_CombStep(benchmark::State& state)
{
    const hair::Head* head = head_for(kHeads[0]);
    hair::FillOptions options;
    options.wisps = 400;
    options.length_cm = 10.0;
    hair::StyleDocument doc = hair::edit::new_document(*head, "bench");
    hair::fill_document(doc, *head, options, hair::FillMode::ReplaceAll);
    std::vector<std::uint32_t> ids;
    for (const hair::Wisp& w : doc.wisps)
        ids.push_back(w.id);
    const double px = 20.0;
    hair::edit::BrushView view;
    view.project = [&](const glm::dvec3& p) { return glm::dvec2(p.x * px, p.z * px); };
    view.unproject_motion = [&](const glm::dvec3&, const glm::dvec2& m) {
        return glm::dvec3(m.x / px, 0.0, m.y / px);
    };
    view.constrain = [&](const glm::dvec3& p) { return head->volume().push_out(p, 0.1); };
    hair::edit::BrushSettings settings;
    settings.radius = 60.0;
    const bool generate = state.range(0) != 0;
    std::size_t touched = 0, strands = 0, steps = 0;
    double x = -100.0;
    for (auto _ : state)
    {
        const auto moved =
            hair::edit::brush_step(doc, ids, settings, view, {x, 0.0}, {x + 10.0, 0.0});
        x = x >= 100.0 ? -100.0 : x + 10.0;
        touched += moved.size();
        ++steps;
        if (generate)
        {
            hair::StyleDocument after = doc;
            for (const auto& [id, positions] : moved)
                hair::edit::set_control_point_positions(after, id, positions);
            for (const auto& [id, positions] : moved)
            {
                hair::HairStrands out;
                hair::generate_wisp(after, id, *head, out);
                strands += out.strand_count();
            }
        }
    }
    state.counters["wisps_touched"] = static_cast<double>(touched) / static_cast<double>(steps);
    state.counters["strands"] = static_cast<double>(strands) / static_cast<double>(steps);
}

} // namespace

BENCHMARK(BM_CombStep)
    ->ArgNames({"generate"})
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_Fill)
    ->ArgNames({"head", "wisps", "refined"})
    ->Args({0, 400, 0})
    ->Args({1, 400, 0})
    ->Args({2, 400, 0})
    ->Args({3, 400, 0})
    ->Args({2, 400, 1})
    ->Args({3, 400, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_RefineScalp)
    ->ArgNames({"head"})
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
