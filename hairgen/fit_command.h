#pragma once
// hairgen fit: a style whose wisps are fitted to captured hair on a head (hair/fit/style_fit.h),
// one style per K asked for, and a CSV table of every fit's figures.

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace hairgen {

struct FitCommandOptions
{
    HeadOptions head;
    std::string hair;              //!< the reference hair file
    std::string hair_units;        //!< its unit when the format has none
    std::vector<double> transform; //!< empty, or scale qw qx qy qz tx ty tz (head units)
    std::vector<int> wisps;        //!< one K or several
    std::string out;               //!< STYLE.json; several K: STYLE_K<k>.json each
    std::string table;             //!< the CSV table; default: STYLE.csv beside --out
    std::string name;              //!< style name; default: the stem of each style file
    std::uint64_t seed{1};
    double root_tolerance{0.1}; //!< cm
    bool snap_roots{false};
    std::string key{"mean"};
    double key_tolerance{0.02}; //!< cm
    bool compare{true};         //!< regenerate each style and compare it with the reference
    int threads{0};
};

//! Adds the `fit` subcommand and its options to `app`.
CLI::App* add_fit_command(CLI::App& app, FitCommandOptions& options);

//! The style files of a fit: --out for one K, else `<stem>_K<k>.json` beside it for each K.
std::vector<std::string> fit_style_paths(const FitCommandOptions& options);

//! Reads the reference into the head's units and frame, fits a style for each K, writes the styles
//! (each with its fit record, hair/fit/fit_export.h) and the table, all or none; prints a summary
//! per K. Returns the exit code; libhair errors propagate (main reports them).
int run_fit(const FitCommandOptions& options);

} // namespace hairgen
