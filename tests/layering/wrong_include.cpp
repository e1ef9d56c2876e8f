// A deliberately wrong include for the layering tests (tests/layering/CMakeLists.txt): each probe
// target compiles this file with WRONG_INCLUDE set to a header its layer must not see, and the
// test expects the compiler to report that header as not found.
#include WRONG_INCLUDE
