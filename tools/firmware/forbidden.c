/* What `make cross` must refuse, one of each kind: `make test-cross` scans
 * this object for M0+, M4F and RV32IMF and fails unless the scan finds a
 * double-precision helper, a double libm function and the heap and stdio.
 * Not part of the library. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

double canary_promote(float x);
double canary_libm(double x);
void *canary_heap(size_t n);

double canary_promote(float x) { return (double)x * 1.5; }   /* f2d, dmul */
double canary_libm(double x) { return sin(x); }
void *canary_heap(size_t n)
{
    void *p = malloc(n);
    printf("%p\n", p);
    return p;
}
