#pragma once
// hairgen fill: a new style whose wisps fill the scalp of a head (hair/style/scalp_fill.h).

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace hairgen {

struct FillCommandOptions
{
    HeadOptions head;
    int wisps{400};
    double length{10.0}; // cm
    std::string part{"centre"};
    std::string part_along; //!< a file of triangle indices: the parting drawn as a strip
    std::string flow{"back"};
    std::string refine_scalp; //!< "auto" or 0..4: refine the head's scalp first (scalp_refine.h)
    std::string head_out;     //!< where the refined head goes; default <stem>_head.obj
    std::uint64_t seed{1};
    std::string name;
    std::string out;
};

//! Adds the `fill` subcommand and its options to `app`.
CLI::App* add_fill_command(CLI::App& app, FillCommandOptions& options);

//! Loads the head, fills its scalp with --wisps wisps of --length cm and writes the style to
//! --out. Returns the exit code; libhair errors propagate (main reports them).
int run_fill(const FillCommandOptions& options);

} // namespace hairgen
