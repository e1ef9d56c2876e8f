// The hairstudio Python module: libhair's heads, styles, generation and export, hair import,
// statistics, comparison and parameter sweeps (docs/python.md).

#include "bindings.h"

PYBIND11_MODULE(hairstudio, m)
{
    m.doc() = "Hair Studio's core library (libhair) from Python.\n\n"
              "Load a head and a style, edit wisps and their parameters, generate the strands "
              "(numpy views of the C++ buffers, bit-identical for any thread count) and write "
              "them; read captured hair, measure hair (the figures of hairgen stats), compare two "
              "sets (hairgen compare) and run the runs of a parameter sweep (hairgen sweep).\n\n"
              "    import hairstudio as hs\n"
              "    head = hs.Head.load(hs.default_head_path())\n"
              "    style = hs.Style.load(hs.demo_style_path(\"smooth_medium\"))\n"
              "    hair = hs.generate(style, head)\n"
              "    hair.points.shape   # (N, 3) float32, head units\n\n"
              "Errors are the exception classes of this module (HairError and its subclasses), "
              "with libhair's messages.";
    m.attr("__version__") = HAIR_VERSION;

    hairpy::bind_errors(m);
    hairpy::bind_head(m);
    hairpy::bind_style(m);
    // The Hair class is returned so that later bindings can extend it.
    pybind11::class_<hairpy::Hair> hair_class = hairpy::bind_generation(m);
    hairpy::bind_import(m, hair_class);
    hairpy::bind_statistics(m, hair_class);
    hairpy::bind_compare(m);
    hairpy::bind_sweep(m);
    hairpy::bind_fit(m);
}
