// Positive control: libhair's own sources see its public and private headers.
#include "base/json_reader.h"
#include "hair/geometry/mesh.h"
