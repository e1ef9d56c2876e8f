#include "hair/io/hair_transform.h"

#include <cmath>
#include <string>

#include "hair/base/errors.h"

namespace hair {

namespace {

double cm_per_unit_checked(const LengthUnit& unit)
{
    if (!std::isfinite(unit.cm_per_unit) || unit.cm_per_unit <= 0.0)
        throw InvalidInputException("length unit '" + unit.name +
                                    "': cm_per_unit must be finite and > 0, got " +
                                    std::to_string(unit.cm_per_unit));
    return unit.cm_per_unit;
}

} // namespace

SimilarityTransform compose(const SimilarityTransform& b, const SimilarityTransform& a)
{
    // b(a(p)) = sb Rb (sa Ra p + ta) + tb = (sb sa) (Rb Ra) p + (sb Rb ta + tb).
    SimilarityTransform t;
    t.scale = b.scale * a.scale;
    t.rotation = b.rotation * a.rotation;
    t.translation = b.scale * (b.rotation * a.translation) + b.translation;
    return t;
}

SimilarityTransform unit_conversion(const LengthUnit& from, const LengthUnit& to)
{
    SimilarityTransform t;
    t.scale = cm_per_unit_checked(from) / cm_per_unit_checked(to);
    return t;
}

void compute_strand_lengths(HairStrands& strands)
{
    check_strand_offsets(strands);
    const std::size_t n = strands.strand_count();
    strands.lengths.resize(n);
    for (std::size_t s = 0; s < n; ++s)
    {
        const float* p = strands.strand_points(s);
        double length = 0.0;
        for (std::uint32_t i = 1; i < strands.strand_size(s); ++i)
        {
            const double dx = double{p[3 * i]} - double{p[3 * i - 3]};
            const double dy = double{p[3 * i + 1]} - double{p[3 * i - 2]};
            const double dz = double{p[3 * i + 2]} - double{p[3 * i - 1]};
            length += std::sqrt(dx * dx + dy * dy + dz * dz);
        }
        strands.lengths[s] = static_cast<float>(length);
    }
}

void check_similarity(const SimilarityTransform& t)
{
    if (!std::isfinite(t.scale) || t.scale <= 0.0)
        throw InvalidInputException("similarity transform: scale must be finite and > 0, got " +
                                    std::to_string(t.scale));
    const double norm = std::sqrt(t.rotation.w * t.rotation.w + t.rotation.x * t.rotation.x +
                                  t.rotation.y * t.rotation.y + t.rotation.z * t.rotation.z);
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-9)
        throw InvalidInputException(
            "similarity transform: rotation must be a unit quaternion, its norm is " +
            std::to_string(norm));
    if (!std::isfinite(t.translation.x) || !std::isfinite(t.translation.y) ||
        !std::isfinite(t.translation.z))
        throw InvalidInputException("similarity transform: translation is not finite");
}

void transform_strands(HairStrands& strands, const SimilarityTransform& t)
{
    check_similarity(t);
    check_strand_offsets(strands);

    // Two passes, so that a point leaving float32 range is refused with `strands` untouched.
    const glm::dmat3 m = t.scale * glm::mat3_cast(t.rotation);
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t s = 0; s < strands.strand_count(); ++s)
            for (std::uint32_t i = strands.strand_offsets[s]; i < strands.strand_offsets[s + 1];
                 ++i)
            {
                float* p = strands.points.data() + 3 * std::size_t{i};
                const glm::dvec3 q = m * glm::dvec3(p[0], p[1], p[2]) + t.translation;
                const float x = static_cast<float>(q.x), y = static_cast<float>(q.y),
                            z = static_cast<float>(q.z);
                if (pass == 0)
                {
                    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
                        throw InvalidInputException("similarity transform: point " +
                                                    std::to_string(i - strands.strand_offsets[s]) +
                                                    " of strand " + std::to_string(s) +
                                                    " does not stay finite in float32");
                    continue;
                }
                p[0] = x;
                p[1] = y;
                p[2] = z;
            }
    for (HairStrands::WispRange& range : strands.wisps)
    {
        range.key_length *= t.scale;
        range.area *= t.scale * t.scale;
    }
    compute_strand_lengths(strands);
}

} // namespace hair
