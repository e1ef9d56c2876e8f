#pragma once

namespace hair {

//! Natural logarithm from +, -, *, / and frexp/ldexp only, so that it gives the same bits on
//! every IEEE-754 machine and standard library (std::log is not required to). Accurate to a few
//! ulp for finite x > 0. Precondition: x > 0 and finite.
double deterministic_log(double x);

} // namespace hair
