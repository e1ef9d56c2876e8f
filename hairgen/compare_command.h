#pragma once
// hairgen compare: compare two hair sets, A (a hair file or a generated style) against a reference
// B, on one head (hair/analysis/hair_compare.h).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "hair/analysis/comparison_export.h"
#include "hair/analysis/hair_compare.h"

namespace hairgen {

//! One compared set: a hair file or a style (exactly one of them).
struct CompareInput
{
    std::string hair;                  //!< a hair file any reader reads
    std::string style;                 //!< a style document, generated as `generate` does
    std::optional<std::uint64_t> seed; //!< the style's seed override
    double preview{1.0};               //!< the fraction of the style's strands generated
    std::string units;                 //!< the hair file's unit (mm, cm, dm, m), if it has none
    std::vector<double> transform;     //!< empty, or scale qw qx qy qz tx ty tz (head units)
};

struct CompareCommandOptions
{
    HeadOptions head;
    CompareInput a;
    CompareInput b;
    int samples{16};
    double off_scalp_tolerance_cm{0.01};
    //! The point match: left out with --no-point-match; --point-spacing (cm, 0 = the strands'
    //! own points); --point-threshold D ANGLE pairs (cm, degrees), empty for the defaults.
    bool no_point_match{false};
    double point_spacing_cm{hair::PointMatchOptions{}.spacing_cm};
    std::vector<double> point_thresholds; //!< d1 angle1 d2 angle2 ...
    int threads{0};
    std::string out;

    //! The comparison's options (hair::CompareOptions) these set.
    hair::CompareOptions compare_options() const;
};

//! A comparison as `hairgen compare` computes it, before it is written.
struct ComparisonRun
{
    hair::HairComparison comparison;
    hair::ComparisonSources sources; //!< the sets as given, the head's path and SHA-256
    hair::LengthUnit units;          //!< the head's
    double load_ms{0.0};             //!< reading or generating both sets
    double compare_ms{0.0};
};

//! Adds the `compare` subcommand and its options to `app`.
CLI::App* add_compare_command(CLI::App& app, CompareCommandOptions& options);

//! Reads or generates both sets on one head and compares them, after checking --out (its
//! extension, not an input). libhair errors propagate.
ComparisonRun compute_comparison(const CompareCommandOptions& options);

//! The --scalp file of `options` as a provenance record names it, if one was given.
std::optional<hair::InputFile> scalp_input(const HeadOptions& options);

//! compute_comparison, then writes every figure to --out (.json or .csv) with its provenance
//! record (comparison_provenance; in the JSON, beside a CSV in its sidecar). Returns the exit
//! code; libhair errors propagate (main reports them).
int run_compare(const CompareCommandOptions& options);

} // namespace hairgen
