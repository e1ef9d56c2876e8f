#pragma once

#include <vector>

#include "hair/generation/hair_strands.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/geometry/rotation_minimizing_frames.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"

namespace hair {

//! The key strand of a wisp, sampled and framed once; every member is built from it.
struct KeyStrand
{
    SampledCurve curve;
    std::vector<Frame> frames; //!< rotation-minimising frames at each sample
    double length{0.0};        //!< first-order arc length (head units)
};

//! The key strand spline of a wisp: its control points with its parameterisation.
//! \throw InvalidInputException as the CatmullRomSpline constructor.
CatmullRomSpline key_strand_spline(const Wisp& wisp);

//! The polyline points per spline segment of the wisp's key strand and members: the wisp's
//! samples_per_segment, or with shape operators (curl, wave, frizz, twist) enabled at least
//! enough for 12 points per curl turn, wave period, frizz cycle (at its highest frequency) or
//! twist turn over the mean segment (control polygon length / segments), at most 256.
int member_samples_per_segment(const Wisp& wisp, const LengthUnit& units);

//! Samples the key strand with the wisp's parameterisation and member_samples_per_segment, and frames
//! it with RMFs whose first normal is the scalp normal at the root.
KeyStrand build_key_strand(const Wisp& wisp, const Head& head);

//! One polyline per wisp: its key strand sampled like its members (for export and checks).
void key_strands(const StyleDocument& doc, const Head& head, HairStrands& out);

} // namespace hair
