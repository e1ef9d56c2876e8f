// libFuzzer target: load_mesh on arbitrary bytes, in the format HAIR_FUZZ_EXTENSION names
// (".obj", ".ply", ".stl" or ".off"; one binary per format). A broken file must end in a
// hair::HairError; anything else (a crash, another exception, a sanitizer report, a huge
// allocation, a hang) is a finding. What loads must be a valid mesh.

#include <cmath>

#include "fuzz_input_file.h"
#include "hair/base/errors.h"
#include "hair/head/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string& path = hair::fuzz::write_input(data, size, HAIR_FUZZ_EXTENSION);
    try
    {
        hair::MeshLoadReport report;
        const hair::TriangleMesh mesh = hair::load_mesh(path, &report);
        HAIR_FUZZ_CHECK(mesh.triangle_count() > 0);
        for (const hair::Triangle& t : mesh.triangles)
            for (std::uint32_t v : t)
                HAIR_FUZZ_CHECK(v < mesh.vertex_count());
        for (const glm::dvec3& p : mesh.positions)
            HAIR_FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
        HAIR_FUZZ_CHECK(report.file_to_mesh_vertex.size() == report.file_vertices);
        for (std::uint32_t v : report.file_to_mesh_vertex)
            HAIR_FUZZ_CHECK(v < mesh.vertex_count());
    }
    catch (const hair::HairError&)
    {}
    return 0;
}
