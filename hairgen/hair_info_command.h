#pragma once
// `hairgen hair-info`: counts, bounding box and length statistics of any hair file libhair reads,
// and with --head the roots' density per scalp triangle (hair/analysis/hair_statistics.h).

#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace hairgen {

struct HairInfoOptions
{
    std::string path;
    bool json{false};
    bool keep_single_point_strands{false};
    HeadOptions head;       //!< --head etc.: a head to attribute the roots to (none: no map)
    std::string hair_units; //!< the file's unit when its format has none (with --head)
    double off_scalp_tolerance_cm{0.01};
};

//! Adds the `hair-info` subcommand to `app`, filling `options` when it is parsed.
CLI::App* add_hair_info_command(CLI::App& app, HairInfoOptions& options);

//! Prints the description of options.path (text, or JSON with --json): counts, bounds, the
//! strand lengths (hair::length_statistics), and with --head the root density map
//! (hair::root_density_map: roots, area and density of every scalp triangle, the hair read into
//! the head's units); returns the exit code.
//! \throw hair::HairError (and its subclasses) when the file cannot be read.
int run_hair_info(const HairInfoOptions& options);

} // namespace hairgen
