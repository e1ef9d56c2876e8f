#include "stats_command.h"

#include <chrono>
#include <cstdio>

#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "hair/base/file_transaction.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;

namespace hairgen {

CLI::App* add_stats_command(CLI::App& app, StatsOptions& opt)
{
    CLI::App* cmd = app.add_subcommand(
        "stats", "generate a style and write its statistics (densities, lengths against the "
                 "requested distribution, offsets per control point, root density per triangle)");
    cmd->add_option("--style", opt.style, "style document (JSON)")->required();
    add_head_options(*cmd, opt.head, "head mesh (OBJ, PLY, STL, OFF); default: the style's head");
    cmd->add_option("--out", opt.out, "output .json or .csv")->required();
    cmd->add_option("--bins", opt.bins, "length histogram bins")
        ->check(CLI::Range(1, hair::max_histogram_bins));
    cmd->add_option("--seed", opt.seed, "generate with this seed instead of the style's");
    cmd->add_option("--threads", opt.threads,
                    "worker threads (0 = all); output does not depend on it")
        ->check(CLI::NonNegativeNumber);
    add_memory_budget_option(*cmd, opt.memory_budget);
    return cmd;
}

int run_stats(const StatsOptions& opt)
{
    const StyleOnHead loaded = load_style_on_head(opt.head, opt.style);
    check_output(opt.out, "--out", {loaded.style_path, loaded.head.source_path()}, true);
    // The statistics and their sidecar together or not at all.
    hair::FileTransaction files;
    files.stage(opt.out);

    hair::GenerationOptions gen;
    gen.threads = opt.threads;
    gen.memory_budget_bytes = opt.memory_budget;
    if (opt.seed)
    {
        gen.override_seed = true;
        gen.seed = *opt.seed;
    }
    hair::StatisticsOptions options;
    options.bins = opt.bins;
    options.seed = opt.seed;

    const hair::Provenance base = base_provenance(loaded, opt.head);
    const hair::Provenance record = hair::statistics_provenance(
        program_info(), base.style, base.head, base.units, base.scalp, base.style_seed, opt.seed,
        hair::StatisticsSettings{options.bins, options.min_expected,
                                 options.off_scalp_tolerance_cm},
        opt.threads, opt.out);

    hair::HairStrands strands;
    hair::StyleStatistics stats;
    const auto t0 = std::chrono::steady_clock::now();
    hair::with_error_context(loaded.context + ": ",
                             [&] { hair::generate_style(loaded.doc, loaded.head, strands, gen); });
    const auto t1 = std::chrono::steady_clock::now();
    hair::with_error_context(loaded.context + ": ", [&] {
        stats = hair::style_statistics(loaded.doc, loaded.head, strands, options);
    });
    const auto t2 = std::chrono::steady_clock::now();
    files.write(opt.out,
                [&](const std::string& path) { hair::write_statistics(stats, path, &record); });
    files.commit();
    using ms = std::chrono::duration<double, std::milli>;
    std::printf("hairgen: wrote %s: %zu wisps, %zu strands (generated in %.1f ms, statistics in "
                "%.1f ms)\n",
                opt.out.c_str(), stats.wisps.size(), strands.strand_count(), ms(t1 - t0).count(),
                ms(t2 - t1).count());
    if (stats.head_collision)
        std::printf("hairgen: head: %llu of %llu member points inside; %llu moved out to %g cm "
                    "(largest move %.3f cm)\n",
                    static_cast<unsigned long long>(stats.head.points_inside),
                    static_cast<unsigned long long>(stats.head.points_checked),
                    static_cast<unsigned long long>(stats.head.points_pushed), stats.head_margin_cm,
                    stats.head.max_push_cm);
    return 0;
}

} // namespace hairgen
