#include "hair/base/deterministic_math.h"

#include <bit>
#include <cmath>
#include <cstdint>

namespace hair {

double deterministic_log(double x)
{
    // x = m * 2^e with m in [sqrt(1/2), sqrt(2)). For a positive normal x the exponent and the
    // mantissa come from its bits (what frexp returns, without a call); anything else takes
    // frexp itself.
    int e = 0;
    double m = 0.0;
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
    if (biased != 0 && biased != 0x7ff && (bits >> 63) == 0)
    {
        e = biased - 1022;
        m = std::bit_cast<double>((bits & 0x000fffffffffffffull) | 0x3fe0000000000000ull);
    }
    else
        m = std::frexp(x, &e); // m in [0.5, 1)
    if (m < 0.70710678118654752440)
    {
        m *= 2.0;
        --e;
    }
    // log(m) = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.1716: the odd series converges
    // by a factor s^2 < 0.0295 per term, so 13 terms reach below 1e-18 relative.
    const double s = (m - 1.0) / (m + 1.0);
    const double t = s * s;
    // 1 / (2k + 1), folded at compile time to the same correctly rounded quotients.
    static constexpr double c[13] = {1.0,        1.0 / 3.0,  1.0 / 5.0,  1.0 / 7.0,  1.0 / 9.0,
                                     1.0 / 11.0, 1.0 / 13.0, 1.0 / 15.0, 1.0 / 17.0, 1.0 / 19.0,
                                     1.0 / 21.0, 1.0 / 23.0, 1.0 / 25.0};
    // sum_k c_k t^k by Estrin's scheme: four levels of independent products instead of a chain
    // of twelve (every term is positive, so the order costs no accuracy).
    const double t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
    const double p0 = c[0] + c[1] * t, p1 = c[2] + c[3] * t, p2 = c[4] + c[5] * t;
    const double p3 = c[6] + c[7] * t, p4 = c[8] + c[9] * t, p5 = c[10] + c[11] * t;
    const double q0 = p0 + p1 * t2, q1 = p2 + p3 * t2, q2 = p4 + p5 * t2;
    const double sum = (q0 + q1 * t4) + (q2 + c[12] * t4) * t8;
    constexpr double ln2_hi = 6.93147180369123816490e-01; // ln 2 split so e * ln2_hi is exact
    constexpr double ln2_lo = 1.90821492927058770002e-10;
    const double de = static_cast<double>(e);
    return de * ln2_hi + (2.0 * s * sum + de * ln2_lo);
}

} // namespace hair
