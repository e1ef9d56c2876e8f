#pragma once
// hairgen stats: generate a style and write its statistics (hair/analysis/hair_statistics.h).

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "hair/generation/wisp_generator.h"

namespace hairgen {

struct StatsOptions
{
    HeadOptions head;
    std::string style;
    std::string out;
    std::optional<std::uint64_t> seed;
    int bins{20};
    int threads{0};
    std::uint64_t memory_budget{hair::default_memory_budget_bytes};
};

//! Adds the `stats` subcommand and its options to `app`.
CLI::App* add_stats_command(CLI::App& app, StatsOptions& options);

//! Generates the style as `generate` does and writes every figure to --out (.json or .csv).
//! Returns the exit code; libhair errors propagate (main reports them).
int run_stats(const StatsOptions& options);

} // namespace hairgen
