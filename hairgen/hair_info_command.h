#pragma once
// `hairgen hair-info`: counts, bounding box and length statistics of any hair file libhair reads.

#include <string>

#include <CLI/CLI.hpp>

namespace hairgen {

struct HairInfoOptions
{
    std::string path;
    bool json{false};
    bool keep_single_point_strands{false};
};

//! Adds the `hair-info` subcommand to `app`, filling `options` when it is parsed.
CLI::App* add_hair_info_command(CLI::App& app, HairInfoOptions& options);

//! Prints the description of options.path (text, or JSON with --json); returns the exit code.
//! \throw hair::HairError (and its subclasses) when the file cannot be read.
int run_hair_info(const HairInfoOptions& options);

} // namespace hairgen
