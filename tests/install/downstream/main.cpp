// A downstream program on an installed libhair: the installed default head and demo style, one
// wisp generated, its strand count printed.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "hair/base/build_info.h"
#include "hair/base/data_folder.h"
#include "hair/generation/hair_strands.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"

int main()
{
    try
    {
        const std::filesystem::path data = hair::data_folder();
        const hair::Head head =
            hair::Head::load((data / "mannequin_head.obj").string(), hair::LengthUnit{"cm", 1.0});
        const hair::StyleDocument doc =
            hair::load_style((data / "styles" / "smooth_medium.json").string());
        if (doc.wisps.empty())
        {
            std::fprintf(stderr, "downstream: the demo style has no wisp\n");
            return 1;
        }
        hair::HairStrands strands;
        hair::generate_wisp(doc, doc.wisps.front().id, head, strands);
        std::printf("libhair %s\ndata folder: %s\nwisp %u: %zu strands\n", hair::build_version(),
                    data.c_str(), doc.wisps.front().id, strands.strand_count());
        return strands.strand_count() > 0 ? 0 : 1;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "downstream: %s\n", e.what());
        return 1;
    }
}
