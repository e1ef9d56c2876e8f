#pragma once
// hairgen compare: compare two hair sets, A (a hair file or a generated style) against a reference
// B, on one head (libhair/hair_compare.h).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace hairgen {

//! One compared set: a hair file or a style (exactly one of them).
struct CompareInput
{
    std::string hair;                    //!< a hair file any reader reads
    std::string style;                   //!< a style document, generated as `generate` does
    std::optional<std::uint64_t> seed;   //!< the style's seed override
    double preview{1.0};                 //!< the fraction of the style's strands generated
    std::string units;                   //!< the hair file's unit (mm, cm, dm, m), if it has none
    std::vector<double> transform;       //!< empty, or scale qw qx qy qz tx ty tz (head units)
};

struct CompareCommandOptions
{
    HeadOptions head;
    CompareInput a;
    CompareInput b;
    int samples{16};
    double off_scalp_tolerance_cm{0.01};
    int threads{0};
    std::string out;
};

//! Adds the `compare` subcommand and its options to `app`.
CLI::App* add_compare_command(CLI::App& app, CompareCommandOptions& options);

//! Reads or generates both sets on one head, compares them and writes every figure to --out
//! (.json or .csv). Returns the exit code; libhair errors propagate (main reports them).
int run_compare(const CompareCommandOptions& options);

} // namespace hairgen
