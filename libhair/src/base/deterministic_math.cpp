#include "hair/base/deterministic_math.h"

#include <cmath>

namespace hair {

double deterministic_log(double x)
{
    // x = m * 2^e with m in [sqrt(1/2), sqrt(2)); frexp/ldexp are exact.
    int e = 0;
    double m = std::frexp(x, &e); // m in [0.5, 1)
    if (m < 0.70710678118654752440)
    {
        m *= 2.0;
        --e;
    }
    // log(m) = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.1716: the odd series converges
    // by a factor s^2 < 0.0295 per term, so 12 terms reach below 1e-18 relative.
    const double s = (m - 1.0) / (m + 1.0);
    const double s2 = s * s;
    // 1 / (2k + 1), folded at compile time to the same correctly rounded quotients.
    static constexpr double inv_odd[13] = {
        1.0,        1.0 / 3.0,  1.0 / 5.0,  1.0 / 7.0,  1.0 / 9.0,  1.0 / 11.0, 1.0 / 13.0,
        1.0 / 15.0, 1.0 / 17.0, 1.0 / 19.0, 1.0 / 21.0, 1.0 / 23.0, 1.0 / 25.0};
    double sum = inv_odd[12];
    for (int k = 11; k >= 0; --k)
        sum = inv_odd[k] + s2 * sum;
    constexpr double ln2_hi = 6.93147180369123816490e-01; // ln 2 split so e * ln2_hi is exact
    constexpr double ln2_lo = 1.90821492927058770002e-10;
    const double de = static_cast<double>(e);
    return de * ln2_hi + (2.0 * s * sum + de * ln2_lo);
}

} // namespace hair
