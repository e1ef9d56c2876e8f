// Generation throughput on the default head: the whole pipeline (plans, key strands and RMFs,
// roots, lengths, offsets, output buffer) for 1,000-100,000 strands.
//
//   scripts/bench.sh   (release build, 5 repetitions, medians)
//
// Arguments of each case: strands, control points per key strand, samples per segment, threads.

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "bench_style.h"

namespace {

using bench::default_head;
using bench::make_style;

void set_counters(benchmark::State& state, const hair::HairStrands& hair)
{
    const double strands = static_cast<double>(hair.strand_count());
    const double points = static_cast<double>(hair.point_count());
    state.counters["strands"] = strands;
    state.counters["points"] = points;
    state.counters["strands/s"] =
        benchmark::Counter(strands, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["points/s"] =
        benchmark::Counter(points, benchmark::Counter::kIsIterationInvariantRate);
    // Output bytes per point: xyz float32, plus per-strand offset and length spread over points.
    state.counters["bytes/point"] = (points * 12.0 + strands * 8.0) / points;
}

// The case's style: arguments strands, control points, samples per segment.
hair::StyleDocument style_for(const benchmark::State& state, const hair::Head& head)
{
    return make_style(head, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                      static_cast<int>(state.range(2)));
}

hair::GenerationOptions options_for(const benchmark::State& state)
{
    hair::GenerationOptions options;
    options.threads = static_cast<int>(state.range(3));
    return options;
}

// Steady state of interactive editing: the output buffers are reused between generations.
void BM_Generate(benchmark::State& state)
{
    const hair::Head& head = default_head();
    const hair::StyleDocument doc = style_for(state, head);
    const hair::GenerationOptions options = options_for(state);
    hair::HairStrands hair;
    hair::generate_style(doc, head, hair, options);
    for (auto _ : state)
    {
        hair::generate_style(doc, head, hair, options);
        benchmark::DoNotOptimize(hair.points.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, hair);
}

// A fresh HairStrands every time (the first generation after loading a style): allocation, and
// page faults where the memory is new. Freed point buffers are kept for the next one
// (hair::allocate_point_block), so after the first iteration this reuses pages.
void BM_GenerateColdBuffer(benchmark::State& state)
{
    const hair::Head& head = default_head();
    const hair::StyleDocument doc = style_for(state, head);
    const hair::GenerationOptions options = options_for(state);
    hair::HairStrands hair;
    for (auto _ : state)
    {
        hair::HairStrands fresh;
        hair::generate_style(doc, head, fresh, options);
        benchmark::DoNotOptimize(fresh.points.data());
        hair = std::move(fresh);
    }
    set_counters(state, hair);
}

// Memory the process never had (every `hairgen` run): the kept blocks are given back before each
// generation, so every page of the output is faulted in (as 2 MiB pages where the kernel has
// transparent huge pages on madvise, as Debian's has).
void BM_GenerateFirstTouch(benchmark::State& state)
{
    const hair::Head& head = default_head();
    const hair::StyleDocument doc = style_for(state, head);
    const hair::GenerationOptions options = options_for(state);
    hair::HairStrands hair;
    for (auto _ : state)
    {
        state.PauseTiming();
        hair = hair::HairStrands{};
        hair::release_point_blocks();
        state.ResumeTiming();
        hair::generate_style(doc, head, hair, options);
        benchmark::DoNotOptimize(hair.points.data());
    }
    set_counters(state, hair);
}

// The floor the issue names: a plain loop writing 100,000 x 33 offset points in one precomputed
// frame (position + offset components along three axes), no roots, lengths or streams. The ratio
// BM_Generate / BM_PlainOffsetLoop is what to compare across noisy machines.
void BM_PlainOffsetLoop(benchmark::State& state)
{
    const std::size_t strands = static_cast<std::size_t>(state.range(0));
    const std::size_t points = static_cast<std::size_t>(state.range(1));
    std::vector<float> key(3 * points), frame(9 * points);
    for (std::size_t i = 0; i < key.size(); ++i)
        key[i] = static_cast<float>(i) * 0.01f;
    for (std::size_t i = 0; i < frame.size(); ++i)
        frame[i] = static_cast<float>(i % 7) * 0.1f;
    std::vector<float> out(3 * points * strands);
    for (auto _ : state)
    {
        for (std::size_t s = 0; s < strands; ++s)
        {
            const float o0 = 0.01f * static_cast<float>(s % 13), o1 = 0.02f, o2 = -0.01f;
            float* p = out.data() + 3 * points * s;
            for (std::size_t i = 0; i < points; ++i)
            {
                const float* f = frame.data() + 9 * i;
                p[3 * i + 0] = key[3 * i + 0] + o0 * f[0] + o1 * f[3] + o2 * f[6];
                p[3 * i + 1] = key[3 * i + 1] + o0 * f[1] + o1 * f[4] + o2 * f[7];
                p[3 * i + 2] = key[3 * i + 2] + o0 * f[2] + o1 * f[5] + o2 * f[8];
            }
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["points/s"] = benchmark::Counter(static_cast<double>(strands * points),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(BM_PlainOffsetLoop)
    ->ArgNames({"strands", "points"})
    ->Args({100000, 33})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_Generate)
    ->ArgNames({"strands", "cps", "sps", "threads"})
    ->Args({1000, 9, 4, 1})
    ->Args({10000, 9, 4, 1})
    ->Args({100000, 9, 4, 1})
    ->Args({100000, 9, 4, 2})
    ->Args({100000, 17, 4, 1})
    ->Args({100000, 17, 4, 2})
    ->Args({100000, 9, 8, 1})
    ->Args({100000, 17, 8, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_GenerateColdBuffer)
    ->ArgNames({"strands", "cps", "sps", "threads"})
    ->Args({100000, 9, 4, 1})
    ->Args({100000, 9, 4, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_GenerateFirstTouch)
    ->ArgNames({"strands", "cps", "sps", "threads"})
    ->Args({100000, 9, 4, 1})
    ->Args({100000, 9, 4, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
