// Positive control: a program on libhair (hairgen, the Python module, a downstream project) sees
// libhair's public headers, the build information included.
#include "hair/base/build_info.h"
#include "hair/head/head.h"
