// Positive control: widgets' sources see their own headers, libhair's public headers and VTK.
#include <vtkObject.h>

#include "hair/head/head.h"
#include "vtkHairScalpPicker.h"
