#pragma once
// hairgen reproduce: re-run what a provenance record (hair/experiments/provenance.h) describes and write
// the same output, bit for bit, after checking that the input files are the recorded ones.

#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace hairgen {

struct ReproduceOptions
{
    std::string record; //!< a record file, or an output that carries one
    std::string out;
    std::string style; //!< instead of the record's style path
    std::string head;  //!< instead of the record's head path
    std::string scalp; //!< instead of the record's scalp path
    std::string a;     //!< compare records: set A's file, instead of the record's path
    std::string b;     //!< compare records: set B's file, instead of the record's path
};

//! Adds the `reproduce` subcommand and its options to `app`.
CLI::App* add_reproduce_command(CLI::App& app, ReproduceOptions& options);

//! Reads the record, checks the SHA-256 of the style, head (and scalp) files it finds (the
//! record's paths, or --style/--head/--scalp), re-runs the generation (and statistics, or sweep
//! run) the record describes and writes its output to --out, carrying the same record. A compare
//! record: checks the head (and scalp) and both sets' files (the record's paths, or --head,
//! --scalp, --a, --b), reads or generates both sets again and compares them; the output names the
//! recorded paths, so that its bytes are the original's wherever the files are now. --out must
//! have the record's output format.
//! Returns the exit code; libhair errors propagate (main reports them).
int run_reproduce(const ReproduceOptions& options);

} // namespace hairgen
