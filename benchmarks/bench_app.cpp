// Interactive paths of the application on the default head (issue 3's figures):
//  - BM_PickScalpCell: one click's pick (vtkHairScalpPicker on the head actor, 800x600 view);
//  - BM_DragStep: one handle-drag step on a wisp of 2,000 strands x 17 points: the session's
//    move (document copy, undo merge, regeneration of that wisp) plus rebuilding its VTK
//    polylines in place, GPU drawing excluded.
//  - BM_StatisticsWisp / BM_StatisticsStyle (issue 4): the statistics dock's figures on the smooth
//    demo style after an edit: StatisticsModel computing wisp 120's (hair::wisp_statistics), or
//    the whole style's (snapshot of the document and of every strand, then
//    hair::style_statistics, here on this thread; in the app on a worker). The edit (a density
//    change of wisp 120, regenerating it) is outside the timing.
//
//   xvfb-run -a scripts/bench.sh --benchmark_filter=BM_Pick   (the pick needs an X display)
//   build/release/benchmarks/bench_app --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>

#include <QCoreApplication>

#include <glm/geometric.hpp>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "StatisticsModel.h"
#include "StyleSession.h"
#include "hair/generation/wisp_generator.h"
#include "vtkHairConversions.h"
#include "vtkHairScalpPicker.h"

namespace {

void BM_PickScalpCell(benchmark::State& state)
{
    if (!std::getenv("DISPLAY"))
    {
        state.SkipWithError("needs an X display (run under xvfb-run)");
        return;
    }
    const auto head = StyleSession::loadDefaultHead();
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeHeadPolyData(*head);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(data);
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    vtkNew<vtkRenderer> renderer;
    renderer->AddActor(actor);
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetSize(800, 600);
    window->AddRenderer(renderer);
    renderer->GetActiveCamera()->SetPosition(0, 60, 0);
    renderer->GetActiveCamera()->SetViewUp(0, 0, -1);
    renderer->ResetCamera();
    window->Render();
    vtkNew<vtkHairScalpPicker> picker;
    picker->SetHead(head.get());
    picker->SetHeadActor(actor);
    picker->SetRenderer(renderer);
    picker->Pick(400, 300); // builds the locator once, as the first click in the app does
    int hits = 0, k = 0;
    for (auto _ : state)
    {
        // Clicks spread over the top of the head.
        const double x = 300 + (k * 37) % 200, y = 200 + (k * 53) % 200;
        ++k;
        hits += picker->Pick(x, y).has_value() ? 1 : 0;
    }
    state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(k);
}

void BM_DragStep(benchmark::State& state)
{
    StyleSession session;
    session.newStyle(StyleSession::loadDefaultHead());
    const hair::Head& head = session.head();
    // A wisp of about 40 scalp triangles near the crown, density set for 2,000 strands, with a
    // key strand of 5 control points x 4 samples = 17 points.
    std::vector<std::uint32_t> tris(head.scalp_triangles().begin(),
                                    head.scalp_triangles().begin() + 40);
    double area = 0.0;
    for (auto t : tris)
        area += head.triangle_areas()[t];
    const auto id = session.createWisp(tris);
    hair::DistributionParams p = session.wisp(*id)->params;
    p.density = 2000.0 / area;
    p.samples_per_segment = 4;
    session.setParams(*id, p);
    const glm::dvec3 tip = session.wisp(*id)->control_points.back().position;
    session.addControlPoint(*id, tip + glm::dvec3(0.0, 0.5, 0.3));
    const std::size_t moving = session.wisp(*id)->control_points.size() - 1;
    const glm::dvec3 start = session.wisp(*id)->control_points[moving].position;
    vtkSmartPointer<vtkPolyData> polylines = vtkSmartPointer<vtkPolyData>::New();
    int k = 0;
    for (auto _ : state)
    {
        const double t = 0.01 * static_cast<double>(++k % 100);
        session.moveControlPoint(*id, moving, start + glm::dvec3(t, 0.0, 0.0), true);
        hairvtk::MakeStrandsPolyData(session.strands(*id), polylines);
        polylines->Modified();
        benchmark::DoNotOptimize(polylines->GetNumberOfPoints());
    }
    session.finishDrag();
    state.counters["strands"] = static_cast<double>(session.strands(*id).strand_count());
    state.counters["points"] = static_cast<double>(session.strands(*id).point_count());
}

// The demo style with the model wanting `scope`; each iteration edits wisp 120 (untimed) and
// brings the figures up to date.
void StatisticsAfterAnEdit(benchmark::State& state, StatisticsModel::Scope scope)
{
    StyleSession session;
    session.openStyle(StyleSession::defaultStylePath());
    StatisticsModel model(&session);
    const int consumer = 0;
    model.setWisp(120);
    model.setWanted(&consumer, scope, true);
    model.updateNow();
    hair::DistributionParams p = session.wisp(120)->params;
    const double density = p.density;
    double snapshot = 0.0, compute = 0.0;
    int k = 0;
    for (auto _ : state)
    {
        state.PauseTiming();
        p.density = (++k % 2) ? density * 1.25 : density;
        session.setParams(120, p);
        state.ResumeTiming();
        model.updateNow();
        snapshot += model.styleSnapshotMs();
        compute +=
            scope == StatisticsModel::Scope::Wisp ? model.wispComputeMs() : model.styleComputeMs();
    }
    const bool ok = scope == StatisticsModel::Scope::Wisp ? model.wispStatistics() != nullptr
                                                          : model.styleStatistics() != nullptr;
    if (!ok)
        state.SkipWithError("no statistics");
    state.counters["snapshot_ms"] = snapshot / k;
    state.counters["compute_ms"] = compute / k;
    state.counters["strands"] = static_cast<double>(session.totalStrandCount());
}

void BM_StatisticsWisp(benchmark::State& state)
{
    StatisticsAfterAnEdit(state, StatisticsModel::Scope::Wisp);
}

void BM_StatisticsStyle(benchmark::State& state)
{
    StatisticsAfterAnEdit(state, StatisticsModel::Scope::Style);
}

} // namespace

BENCHMARK(BM_StatisticsWisp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StatisticsStyle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PickScalpCell)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DragStep)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
    QCoreApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
