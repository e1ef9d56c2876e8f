#include "cli_common.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <optional>
#include <system_error>

#include "hair/base/build_info.h"
#include "hair/base/data_folder.h"
#include "hair/experiments/provenance_embedding.h"
#include "hair/io/hair_export.h"
#include "hair/base/units.h"
#include "hair/style/open_style.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;

namespace hairgen {

fs::path data_dir()
{
    return hair::data_folder();
}

fs::path default_head_path()
{
    return data_dir() / "mannequin_head.obj";
}
fs::path default_style_path()
{
    return data_dir() / "styles" / "smooth_medium.json";
}

void add_head_options(CLI::App& cmd, HeadOptions& h, const char* head_help)
{
    cmd.add_option("--head", h.path, head_help);
    cmd.add_option("--units", h.units, "units of the head file: mm, cm, dm, m or unitless")
        ->check(CLI::IsMember({"mm", "cm", "dm", "m", "unitless"}));
    cmd.add_option("--scale", h.scale, "cm per unit when --units unitless")
        ->check(CLI::PositiveNumber);
    cmd.add_option("--scalp", h.scalp, "scalp file (triangle indices) instead of the sidecar");
}

void add_memory_budget_option(CLI::App& cmd, std::uint64_t& bytes)
{
    cmd.add_option_function<std::string>(
           "--memory-budget",
           [&bytes](const std::string& text) {
               const std::optional<std::uint64_t> parsed = hair::parse_byte_size(text);
               if (!parsed)
                   throw CLI::ValidationError("--memory-budget",
                                              "'" + text +
                                                  "' is not a size such as 512M, 4G or "
                                                  "1000000 (bytes)");
               bytes = *parsed;
           },
           "refuse a generation estimated to need more memory than this (e.g. 512M, 4G; K, M, G, "
           "T are powers of 1024); default 4G")
        ->type_name("SIZE");
}

hair::StyleHeadOptions style_head_options(const HeadOptions& opt)
{
    hair::StyleHeadOptions options;
    options.head_path = opt.path;
    options.default_head_path = default_head_path().string();
    if (!opt.units.empty())
        options.units = hair::make_length_unit(opt.units, opt.scale);
    if (!opt.scalp.empty())
        options.scalp_path = opt.scalp;
    return options;
}

hair::Head load_head_for(const HeadOptions& opt, const hair::StyleDocument* doc,
                         const fs::path& style_path)
{
    if (doc)
        return hair::load_style_head(style_path, *doc, style_head_options(opt));
    const fs::path path = opt.path.empty() ? default_head_path() : fs::path(opt.path);
    const hair::LengthUnit units = opt.units.empty() ? hair::LengthUnit{"cm", 1.0}
                                                     : hair::make_length_unit(opt.units, opt.scale);
    std::optional<std::string> scalp;
    if (!opt.scalp.empty())
        scalp = opt.scalp;
    return hair::Head::load(path.string(), units, scalp);
}

StyleOnHead load_style_on_head(const HeadOptions& head_options, const std::string& style)
{
    const fs::path style_path = style.empty() ? default_style_path() : fs::path(style);
    hair::StyleOnHead opened = hair::open_style(style_path, style_head_options(head_options));
    const std::string context = style_path.string() + " on " + opened.head.source_path();
    return StyleOnHead{style_path, std::move(opened.doc), std::move(opened.head), context};
}

hair::SimilarityTransform similarity_transform(const std::vector<double>& v)
{
    hair::SimilarityTransform t;
    if (v.empty())
        return t;
    t.scale = v[0];
    t.rotation = glm::dquat(v[1], v[2], v[3], v[4]);
    t.translation = glm::dvec3(v[5], v[6], v[7]);
    return t;
}

bool same_file(const fs::path& a, const fs::path& b)
{
    const auto resolved = [](const fs::path& p) {
        std::error_code ec;
        fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
        return ec ? fs::absolute(p, ec).lexically_normal() : r;
    };
    if (resolved(a) == resolved(b))
        return true;
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

void check_outputs(const std::vector<Output>& outputs, const std::vector<fs::path>& inputs)
{
    // Every file the outputs make: the outputs, then the sidecars of those that have one.
    struct Made
    {
        fs::path path;
        std::string what; // "--keys", "the provenance sidecar of --out"
        std::size_t output;
    };
    std::vector<Made> made;
    for (std::size_t i = 0; i < outputs.size(); ++i)
    {
        const Output& o = outputs[i];
        if (o.summary)
        {
            const std::string ext = lower_extension(o.path);
            if (ext != ".json" && ext != ".csv")
                throw hair::InvalidInputException(o.path.string() + ": " + o.option +
                                                  " must end in .json or .csv");
        }
        else
            hair::hair_format_from_path(o.path.string());
        made.push_back(Made{o.path, o.option, i});
    }
    for (std::size_t i = 0; i < outputs.size(); ++i)
        if (hair::provenance_in_sidecar(outputs[i].path.string()))
            made.push_back(Made{hair::provenance_sidecar_path(outputs[i].path.string()),
                                "the provenance sidecar of " + outputs[i].option, i});

    std::error_code ec;
    for (const Made& m : made)
        for (const fs::path& in : inputs)
            if (fs::exists(m.path, ec) && fs::equivalent(m.path, in, ec))
                throw hair::InvalidInputException(m.path.string() + ": " + m.what +
                                                  " would overwrite the input file " + in.string());
    for (std::size_t j = 0; j < made.size(); ++j)
        for (std::size_t i = 0; i < j; ++i)
            if (made[i].output != made[j].output && same_file(made[i].path, made[j].path))
            {
                // The output first, so that the message reads "--stats ... as the sidecar of
                // --out" whichever way round they were found.
                const bool sidecar_j = j >= outputs.size();
                const Made& a = sidecar_j ? made[i] : made[j];
                const Made& b = sidecar_j ? made[j] : made[i];
                throw hair::InvalidInputException(
                    a.path.string() + ": " + a.what + " names the same file as " + b.what + " (" +
                    outputs[b.output].path.string() + "); give each output its own file");
            }
}

void check_output(const fs::path& out, const char* what, const std::vector<fs::path>& inputs,
                  bool summary)
{
    check_outputs({Output{out, what, summary}}, inputs);
}

std::string output_format(const fs::path& out)
{
    const std::string ext = lower_extension(out);
    return ext.empty() ? ext : ext.substr(1);
}

hair::ProgramInfo program_info()
{
    return hair::ProgramInfo{"hairgen", hair::build_version(), hair::build_git_commit()};
}

std::vector<std::string> canonical_head_arguments(const StyleOnHead& loaded,
                                                  const HeadOptions& options)
{
    const hair::LengthUnit& units = loaded.head.units();
    std::vector<std::string> args = {
        "--head", fs::path(loaded.head.source_path()).lexically_normal().string(), "--units",
        units.name};
    if (units.name == "unitless")
        args.insert(args.end(), {"--scale", format_number(units.cm_per_unit)});
    if (!options.scalp.empty())
        args.insert(args.end(), {"--scalp", fs::path(options.scalp).lexically_normal().string()});
    return args;
}

hair::Provenance base_provenance(const StyleOnHead& loaded, const HeadOptions& options)
{
    hair::Provenance p;
    p.program = program_info();
    p.style = {loaded.style_path.lexically_normal().string(),
               hair::sha256_file(loaded.style_path.string())};
    p.head = {fs::path(loaded.head.source_path()).lexically_normal().string(),
              loaded.head.content_hash()};
    p.units = loaded.head.units();
    if (!options.scalp.empty())
        p.scalp = hair::InputFile{fs::path(options.scalp).lexically_normal().string(),
                                  hair::sha256_file(options.scalp)};
    p.style_seed = loaded.doc.seed;
    return p;
}

} // namespace hairgen
