/* Q(phi) - 1, the increment of the additive attitude update (seed 4.3's Q
 * minus the identity; docs/coning.md "Float32"). */
#include <float.h>
#include <math.h>
#include "versor/att.h"

extern inline vsr_quat vsr_rotvec_expm1(vsr_vec3 phi);
extern inline vsr_quat vsr_rotvec_expm1_small(vsr_vec3 phi, float n2);

/* |phi| >= 0.3 rad: closed form. cos(n/2) - 1 is written -2 sin^2(n/4) so that
 * it keeps its relative precision (1 - cosf loses it all below ~1e-3 rad). */
vsr_quat vsr_rotvec_expm1_large(vsr_vec3 phi)
{
    float n = VSR_SQRTF(phi.x * phi.x + phi.y * phi.y + phi.z * phi.z);
    vsr_quat e;
    if (!(n <= FLT_MAX)) { e.w = 0.0f; e.x = 0.0f; e.y = 0.0f; e.z = 0.0f; return e; }
    float s4 = sinf(0.25f * n);
    float f = sinf(0.5f * n) / n;
    e.w = -2.0f * s4 * s4;
    e.x = f * phi.x; e.y = f * phi.y; e.z = f * phi.z;
    return e;
}
