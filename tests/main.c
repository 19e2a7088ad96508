/* The unit-test runner: the same file runs on the host and on the target.
 * Suites are listed in suites.def, one VT_SUITE(name) per line. */
#include "vt.h"

#define VT_SUITE(name) void suite_##name(void);
#include "suites.def"
#undef VT_SUITE

int main(void)
{
#define VT_SUITE(name) vt_suite = #name; suite_##name();
#include "suites.def"
#undef VT_SUITE
    printf("%lu passed, %lu failed\n", vt_passed, vt_failed);
    return vt_failed ? 1 : 0;
}
