#include "sweep_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <system_error>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "hair/base/atomic_file.h"
#include "hair/base/file_transaction.h"
#include "hair/base/input_file.h"
#include "hair/io/hair_export.h"
#include "hair/experiments/parameter_sweep.h"
#include "hair/experiments/sweep_definition.h"
#include "hair/experiments/provenance_embedding.h"

namespace fs = std::filesystem;

namespace hairgen {

namespace {

struct Shard
{
    std::uint64_t k{1};
    std::uint64_t n{1};
};

Shard parse_shard(const std::string& text)
{
    const std::size_t slash = text.find('/');
    Shard s;
    try
    {
        std::size_t used_k = 0, used_n = 0;
        if (slash == std::string::npos || slash == 0 || text[0] == '-' || text[slash + 1] == '-')
            throw std::invalid_argument(text);
        s.k = std::stoull(text.substr(0, slash), &used_k);
        s.n = std::stoull(text.substr(slash + 1), &used_n);
        if (used_k != slash || used_n != text.size() - slash - 1)
            throw std::invalid_argument(text);
    }
    catch (const std::logic_error&)
    {
        throw hair::InvalidInputException("--shard " + text + ": expected K/N, e.g. 2/8");
    }
    if (s.k < 1 || s.k > s.n)
        throw hair::InvalidInputException("--shard " + text + ": K must be in [1, N]");
    return s;
}

std::string shell_quote(const std::string& s)
{
    const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               std::string_view("_./:=,+-@%").find(c) != std::string_view::npos;
    });
    if (plain)
        return s;
    std::string out = "'";
    for (const char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// A sweep's own files (its definition, a row), refused as libhair refuses a broken input: not a
// regular file, a symlink loop, a NUL byte, more than the memory budget allows.
std::string read_text(const fs::path& path)
{
    return hair::read_file_bounded(path.string(), {"sweep", hair::json_memory_per_byte,
                                                   hair::default_memory_budget_bytes, true});
}

// Everything a sweep's runs share.
struct SweepPlan
{
    StyleOnHead loaded;
    hair::ParameterGrid grid;
    hair::SweepDefinition definition;
    std::vector<std::string> command; // canonical, from "sweep"; a run's adds "--run I"
    fs::path dir;
    std::string header;    // of every row file and of sweep.csv
    hair::Provenance base; // the runs' record without its run
    hair::StatisticsOptions statistics;
    int name_width{5};

    fs::path row_path(std::uint64_t i) const
    {
        std::string name = std::to_string(i);
        if (name.size() < static_cast<std::size_t>(name_width))
            name.insert(0, static_cast<std::size_t>(name_width) - name.size(), '0');
        return dir / "runs" / (name + ".csv");
    }
    fs::path hair_path(std::uint64_t i) const
    {
        return fs::path(row_path(i)).replace_extension("." + definition.hair_format);
    }
};

// The row line of a row file, or nothing when the file is not a finished row of this sweep.
std::optional<std::string> row_line(const SweepPlan& plan, std::uint64_t i, std::string* why)
{
    const fs::path path = plan.row_path(i);
    std::error_code ec;
    if (!fs::exists(path, ec))
    {
        if (why)
            *why = path.string() + ": missing";
        return std::nullopt;
    }
    const std::string text = read_text(path);
    const std::string prefix = std::to_string(i) + ",";
    if (text.compare(0, plan.header.size(), plan.header) != 0)
    {
        if (why)
            *why = path.string() + ": its header is not this sweep's";
        return std::nullopt;
    }
    std::string line = text.substr(plan.header.size());
    if (line.compare(0, prefix.size(), prefix) != 0 || line.empty() || line.back() != '\n' ||
        line.find('\n') != line.size() - 1)
    {
        if (why)
            *why = path.string() + ": not one row of run " + std::to_string(i);
        return std::nullopt;
    }
    return line;
}

bool finished(const SweepPlan& plan, std::uint64_t i)
{
    std::error_code ec;
    const std::string row = plan.row_path(i).string();
    if (!row_line(plan, i, nullptr) || !fs::exists(hair::provenance_sidecar_path(row), ec))
        return false;
    if (plan.definition.hair_format.empty())
        return true;
    const std::string hair_file = plan.hair_path(i).string();
    return fs::exists(hair_file, ec) && (plan.definition.hair_format != "hair" ||
                                         fs::exists(hair::provenance_sidecar_path(hair_file), ec));
}

void execute_run(const SweepPlan& plan, std::uint64_t index, std::mutex& print_mutex)
{
    const auto t0 = std::chrono::steady_clock::now();
    const hair::SweepRun run = plan.grid.run(index);
    hair::HairStrands strands;
    hair::SweepRow row;
    // threads 0: the arena's threads (--jobs), shared with the other runs.
    hair::with_error_context(plan.loaded.context + ": ", [&] {
        row = hair::measure_sweep_run(plan.loaded.doc, plan.loaded.head, run, plan.statistics, 0,
                                      strands);
    });
    hair::Provenance record = plan.base;
    record.command.insert(record.command.end(), {"--run", std::to_string(index)});
    record.seed_override = run.seed;
    record.sweep = hair::SweepRunSettings{index, plan.grid.run_count(), run.settings};
    // A run's files (its strands, its row, their sidecars) appear together or not at all, the
    // row last: a row file that exists is a finished run.
    hair::FileTransaction files;
    if (!plan.definition.hair_format.empty())
    {
        hair::Provenance hair_record = record;
        hair_record.output = hair::OutputKind::Hair;
        hair_record.output_format = plan.definition.hair_format;
        hair_record.statistics.reset();
        // A sweep writes the default layouts (hair_export_options.h), and says so.
        hair::record_export_options(hair_record, {});
        files.write(plan.hair_path(index).string(), [&](const std::string& path) {
            hair::write_hair(strands, plan.loaded.head.units(), path, &hair_record);
        });
    }
    files.write(plan.row_path(index).string(),
                [&](const std::string& path) { write_sweep_row(path, row, record); });
    files.commit();

    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string values;
    for (const hair::ParameterSetting& s : run.settings)
        values += ", " + hair::to_string(s.target) + "=" + format_number(s.value);
    const std::lock_guard<std::mutex> lock(print_mutex);
    std::printf("hairgen: run %llu (seed %llu%s): %llu strands, %.2f s\n",
                static_cast<unsigned long long>(index), static_cast<unsigned long long>(run.seed),
                values.c_str(), static_cast<unsigned long long>(row.strand_count), seconds);
    std::fflush(stdout);
}

// Writes sweep.csv when every run has its row; returns the runs without one.
std::vector<std::uint64_t> merge(const SweepPlan& plan, bool required)
{
    std::vector<std::uint64_t> missing;
    std::string text = plan.header;
    std::string first_problem;
    for (std::uint64_t i = 0; i < plan.grid.run_count(); ++i)
    {
        std::string why;
        if (const std::optional<std::string> line = row_line(plan, i, &why))
            text += *line;
        else
        {
            missing.push_back(i);
            if (first_problem.empty())
                first_problem = why;
        }
    }
    if (missing.empty())
    {
        hair::write_file_atomically((plan.dir / "sweep.csv").string(), text);
        return missing;
    }
    if (required)
    {
        std::string list;
        for (std::size_t k = 0; k < std::min<std::size_t>(missing.size(), 10); ++k)
            list += (k ? ", " : "") + std::to_string(missing[k]);
        throw hair::InvalidInputException(
            plan.dir.string() + ": cannot merge: " + std::to_string(missing.size()) + " of " +
            std::to_string(plan.grid.run_count()) + " runs have no row yet (runs " + list +
            (missing.size() > 10 ? ", ..." : "") + "; " + first_problem + ")");
    }
    return missing;
}

SweepPlan make_plan(const SweepOptions& opt)
{
    StyleOnHead loaded = load_style_on_head(opt.head, opt.style);
    std::vector<hair::ParameterRange> ranges;
    for (const std::string& v : opt.vary)
        ranges.push_back(hair::parse_parameter_range(v, "--vary"));
    const hair::SeedRange seeds = hair::parse_seed_range(opt.seeds, "--seeds");
    hair::ParameterGrid grid(ranges, seeds);
    hair::with_error_context(loaded.context + ": ", [&] { grid.validate(loaded.doc); });

    hair::Provenance base = base_provenance(loaded, opt.head);
    hair::SweepDefinition definition;
    definition.style = base.style;
    definition.head = base.head;
    definition.units = base.units;
    definition.scalp = base.scalp;
    definition.ranges = grid.ranges();
    definition.seeds = seeds;
    definition.statistics.bins = opt.bins;
    definition.hair_format = opt.hair;

    const fs::path dir = fs::path(opt.out).lexically_normal();
    for (const fs::path& own : {dir / "sweep.json", dir / "sweep.csv"})
        for (const fs::path& in : {loaded.style_path, fs::path(loaded.head.source_path())})
            if (same_file(own, in))
                throw hair::InvalidInputException(own.string() + ": --out " + dir.string() +
                                                  " would overwrite the input file " + in.string());
    std::vector<std::string> command = {"sweep", "--style", base.style.path};
    const std::vector<std::string> head_args = canonical_head_arguments(loaded, opt.head);
    command.insert(command.end(), head_args.begin(), head_args.end());
    for (const hair::ParameterRange& r : grid.ranges())
        command.insert(command.end(), {"--vary", hair::to_string(r)});
    command.insert(command.end(), {"--seeds", hair::to_string(seeds), "--out", dir.string()});
    if (!opt.hair.empty())
        command.insert(command.end(), {"--hair", opt.hair});
    command.insert(command.end(), {"--bins", std::to_string(opt.bins)});

    base.command = command;
    base.output = hair::OutputKind::SweepRow;
    base.output_format = "csv";
    base.statistics = definition.statistics;
    base.threads = 0;

    hair::StatisticsOptions statistics;
    statistics.bins = definition.statistics.bins;
    statistics.min_expected = definition.statistics.min_expected;
    statistics.off_scalp_tolerance_cm = definition.statistics.off_scalp_tolerance_cm;

    const std::string header = hair::sweep_csv_header(grid.targets());
    const int width =
        std::max<int>(5, static_cast<int>(std::to_string(grid.run_count() - 1).size()));
    return SweepPlan{std::move(loaded),
                     std::move(grid),
                     std::move(definition),
                     std::move(command),
                     dir,
                     header,
                     std::move(base),
                     statistics,
                     width};
}

// Creates the folder and its sweep.json, or checks that the folder holds this sweep.
void prepare_folder(const SweepPlan& plan)
{
    std::error_code ec;
    fs::create_directories(plan.dir / "runs", ec);
    if (ec)
        throw hair::IOException((plan.dir / "runs").string() +
                                ": cannot create the folder: " + ec.message());
    const fs::path definition_path = plan.dir / "sweep.json";
    if (fs::exists(definition_path, ec))
    {
        const hair::SweepDefinition stored =
            hair::parse_sweep_definition(read_text(definition_path), definition_path.string());
        if (const auto difference = hair::sweep_definition_difference(stored, plan.definition))
            throw hair::InvalidInputException(
                plan.dir.string() + ": holds another sweep (" + *difference +
                "): give another --out, or remove the folder to start again");
        return;
    }
    hair::write_file_atomically(definition_path.string(),
                                hair::serialize_sweep_definition(plan.definition));
}

} // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& opt)
{
    CLI::App* cmd = app.add_subcommand(
        "sweep", "generate and measure a style over a grid of parameter values and seeds: one CSV "
                 "row per run, in parallel, resumable, shardable (docs/experiments.md)");
    cmd->add_option("--style", opt.style, "style document (JSON)")->required();
    add_head_options(*cmd, opt.head, "head mesh (OBJ, PLY, STL, OFF); default: the style's head");
    cmd->add_option("--vary", opt.vary,
                    "WISP.PARAM=START:STOP:STEP (inclusive) or WISP.PARAM=VALUE; WISP a wisp id or "
                    "all; PARAM density, length_sd, max_offset, offset_growth, shape_variation, "
                    "samples_per_segment or a shape operator's number (curl_radius, curl_pitch, "
                    "wave_amplitude, wave_wavelength, twist_turns_per_cm, clump_strength, "
                    "clump_start, clump_exponent, frizz_amplitude, frizz_frequency; setting one "
                    "turns its operator on); lengths in cm on any head, as in the style file; "
                    "repeatable")
        ->required();
    cmd->add_option("--seeds", opt.seeds, "style seeds A:B (inclusive) or A; default 1");
    cmd->add_option("--out", opt.out, "the sweep's folder (created; a rerun resumes it)")
        ->required();
    cmd->add_option("--hair", opt.hair, "also write each run's strands in this format")
        ->check(CLI::IsMember({"hair", "obj", "usda"}));
    cmd->add_option("--bins", opt.bins, "length histogram bins of the chi-square tests")
        ->check(CLI::Range(1, hair::max_histogram_bins));
    cmd->add_option("--jobs", opt.jobs,
                    "runs at once (0 = all cores); the output does not depend on it")
        ->check(CLI::NonNegativeNumber);
    CLI::Option* shard = cmd->add_option(
        "--shard", opt.shard, "run only the runs with index % N == K - 1 (K/N, 1-based K)");
    CLI::Option* run = cmd->add_option("--run", opt.run, "run only the run with this index");
    CLI::Option* merge = cmd->add_flag(
        "--merge", opt.merge, "only write sweep.csv from the rows in the folder (all must exist)");
    cmd->add_flag("--list", opt.list,
                  "print one command per run (of the shard, if given) for a job array or GNU "
                  "parallel, and run nothing");
    shard->excludes(run);
    merge->excludes(shard)->excludes(run);
    return cmd;
}

void write_sweep_row(const std::string& path, const hair::SweepRow& row,
                     const hair::Provenance& record)
{
    std::vector<hair::ParameterTarget> targets;
    for (const hair::ParameterSetting& s : row.settings)
        targets.push_back(s.target);
    // The sidecar first: a row file that exists is a finished run.
    hair::write_provenance_sidecar(path, record);
    hair::write_file_atomically(path, hair::sweep_csv_header(targets) + hair::sweep_csv_line(row));
}

int run_sweep(const SweepOptions& opt, const std::string& program)
{
    const SweepPlan plan = make_plan(opt);
    const std::uint64_t runs = plan.grid.run_count();

    std::vector<std::uint64_t> selected;
    std::string scope;
    if (opt.run)
    {
        plan.grid.run(*opt.run); // range check
        selected.push_back(*opt.run);
        scope = "run " + std::to_string(*opt.run);
    }
    else if (!opt.shard.empty())
    {
        const Shard shard = parse_shard(opt.shard);
        for (std::uint64_t i = shard.k - 1; i < runs; i += shard.n)
            selected.push_back(i);
        scope = "shard " + opt.shard;
    }
    else if (!opt.merge)
    {
        for (std::uint64_t i = 0; i < runs; ++i)
            selected.push_back(i);
        scope = "all runs";
    }

    if (opt.list)
    {
        std::string prefix = shell_quote(program);
        for (const std::string& a : plan.command)
            prefix += " " + shell_quote(a);
        for (const std::uint64_t i : selected)
            std::printf("%s --run %llu\n", prefix.c_str(), static_cast<unsigned long long>(i));
        return 0;
    }

    prepare_folder(plan);
    if (opt.merge)
    {
        merge(plan, true);
        std::printf("hairgen: wrote %s: %llu rows\n", (plan.dir / "sweep.csv").string().c_str(),
                    static_cast<unsigned long long>(runs));
        return 0;
    }

    std::vector<std::uint64_t> pending;
    for (const std::uint64_t i : selected)
        if (!finished(plan, i))
            pending.push_back(i);
    const int jobs = opt.jobs > 0 ? opt.jobs : tbb::info::default_concurrency();
    std::printf(
        "hairgen: sweep %s: %llu runs; %s: %llu runs, %llu already finished (skipped), %llu "
        "to run, %d jobs\n",
        plan.dir.string().c_str(), static_cast<unsigned long long>(runs), scope.c_str(),
        static_cast<unsigned long long>(selected.size()),
        static_cast<unsigned long long>(selected.size() - pending.size()),
        static_cast<unsigned long long>(pending.size()), jobs);
    std::fflush(stdout);

    std::mutex print_mutex;
    tbb::task_arena arena(jobs);
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, pending.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t k = r.begin(); k != r.end(); ++k)
                    // Isolated: a thread waiting inside this run's generation takes only this
                    // run's tasks, never a whole other run (which would hold its memory too).
                    tbb::this_task_arena::isolate(
                        [&] { execute_run(plan, pending[k], print_mutex); });
            },
            tbb::simple_partitioner());
    });

    // Whoever finishes the last run (of any shard, on any machine sharing the folder) merges.
    const std::vector<std::uint64_t> missing = merge(plan, false);
    if (missing.empty())
        std::printf("hairgen: wrote %s: %llu rows\n", (plan.dir / "sweep.csv").string().c_str(),
                    static_cast<unsigned long long>(runs));
    else
        std::printf("hairgen: %llu of %llu runs finished; sweep.csv is written once every run has "
                    "its row (by the call that finishes the last one, or with --merge)\n",
                    static_cast<unsigned long long>(runs - missing.size()),
                    static_cast<unsigned long long>(runs));
    return 0;
}

} // namespace hairgen
