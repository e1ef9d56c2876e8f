// libFuzzer target: read_hair on arbitrary bytes, in the format HAIR_FUZZ_EXTENSION names
// (".hair", ".data", ".tfx", ".obj" or ".usda"; one binary per format). A broken file must end in
// a hair::HairError; anything else is a finding. What is read must be consistent strands.

#include <cmath>

#include "fuzz_input_file.h"
#include "hair/base/errors.h"
#include "hair/io/hair_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string& path = hair::fuzz::write_input(data, size, HAIR_FUZZ_EXTENSION);
    try
    {
        const hair::ImportedHair in = hair::read_hair(path);
        const hair::HairStrands& s = in.strands;
        HAIR_FUZZ_CHECK(s.strand_count() > 0);
        HAIR_FUZZ_CHECK(s.strand_offsets.size() == s.strand_count() + 1);
        HAIR_FUZZ_CHECK(s.strand_offsets.front() == 0 &&
                        s.strand_offsets.back() == s.point_count());
        HAIR_FUZZ_CHECK(s.lengths.size() == s.strand_count());
        HAIR_FUZZ_CHECK(s.points.size() == 3 * s.point_count());
        for (std::size_t k = 0; k + 1 < s.strand_offsets.size(); ++k)
            HAIR_FUZZ_CHECK(s.strand_offsets[k] < s.strand_offsets[k + 1]);
        for (float v : s.points)
            HAIR_FUZZ_CHECK(std::isfinite(v));
        HAIR_FUZZ_CHECK(in.point_colours.empty() || in.point_colours.size() == s.points.size());
        HAIR_FUZZ_CHECK(in.group_names.size() == s.wisps.size());
        std::uint64_t in_ranges = 0;
        for (const hair::HairStrands::WispRange& w : s.wisps)
        {
            HAIR_FUZZ_CHECK(w.first_strand == in_ranges && w.strand_count > 0);
            in_ranges += w.strand_count;
        }
        HAIR_FUZZ_CHECK(in_ranges == s.strand_count());
        HAIR_FUZZ_CHECK(in.file_strands == s.strand_count() + in.dropped_strands);
    }
    catch (const hair::HairError&)
    {}
    return 0;
}
