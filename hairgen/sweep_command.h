#pragma once
// hairgen sweep: run a style over a grid of parameter values and seeds, one CSV row of figures
// per run, in parallel, resumable, shardable across processes and machines sharing the output
// folder (hair/experiments/parameter_sweep.h, hair/experiments/sweep_row.h). docs/experiments.md is the manual.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "hair/experiments/provenance.h"
#include "hair/experiments/sweep_row.h"

namespace hairgen {

struct SweepOptions
{
    HeadOptions head;
    std::string style;
    std::vector<std::string> vary; //!< WISP.PARAM=START:STOP:STEP
    std::string seeds{"1"};        //!< A:B
    std::string out;               //!< the sweep's folder
    std::string hair;              //!< "", "hair", "obj" or "usda": also write each run's strands
    int bins{20};
    int jobs{0};       //!< runs at once (0 = all cores)
    std::string shard; //!< K/N
    std::optional<std::uint64_t> run;
    bool list{false};
    bool merge{false};
};

//! Adds the `sweep` subcommand and its options to `app`.
CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options);

//! Runs the sweep (or lists, or merges) as docs/experiments.md describes. `program` is how
//! hairgen was invoked (argv[0]), for the commands --list prints.
//! Returns the exit code; libhair errors propagate (main reports them).
int run_sweep(const SweepOptions& options, const std::string& program);

//! Writes a run's row file: the sweep's CSV header and the row's line, atomically, after its
//! provenance sidecar `<path>.provenance.json` (so a row file that exists is a finished run).
//! \throw hair::IOException naming the file.
void write_sweep_row(const std::string& path, const hair::SweepRow& row,
                     const hair::Provenance& record);

} // namespace hairgen
