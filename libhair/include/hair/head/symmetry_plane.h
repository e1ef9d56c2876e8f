#pragma once

#include <cstddef>

#include "hair/head/head.h"

namespace hair {

//! Result of fitting a head's left/right symmetry plane.
struct SymmetryFit
{
    Plane plane;
    double rms_residual{0.0}; //!< RMS distance from mirrored samples to the mesh, head units
    std::size_t samples{0};   //!< vertices used in the last iteration (after trimming)
};

//! Fits the plane that best maps the mesh onto itself by reflection, starting from
//! `head.symmetry_plane()`, by point-to-plane ICP: each iteration mirrors up to `max_samples`
//! vertices (an even stride over the vertex list), takes the closest mesh point q and its normal
//! for each mirrored vertex (AABB tree), drops pairs beyond three times the median distance, and
//! takes Gauss-Newton steps on the plane (two tilt angles and the offset) minimising
//! sum (n_q . (mirror(p) - q))^2, solved with Eigen. Deterministic.
SymmetryFit fit_symmetry_plane(const Head& head, int iterations = 8,
                               std::size_t max_samples = 3000);

} // namespace hair
