/* Interpolation between rotations: slerp, nlerp, and the seed's 4.5 form. */
#include "versor/interp.h"
#include "versor/vec3.h"

#include <float.h>
#include <math.h>

/* Below this 4-D angle the slerp weights use their series (exact to float
 * for t in [0, 1]). */
#define SLERP_SERIES_MAX 1e-3f

/* Extrapolation (t outside [0, 1]): a cos(t th) + u sin(t th), u the unit
 * tangent at a towards b on the 4-sphere. Constant rate for any t, with no
 * weights to cancel ((1 - t) a + t b would lose |t| eps, and the weights'
 * series is only good for |t| <= 1). The tangent b - (a.b) a is formed from
 * d = b - a, exact for nearby inputs (Sterbenz), as d - (a.d) a. */
static vsr_quat slerp_extrapolate(vsr_quat a, vsr_quat b, float t)
{
    vsr_quat d = vsr_quat_sub(b, a);
    vsr_quat perp = vsr_quat_sub(d, vsr_quat_scale(a, vsr_quat_dot(a, d)));
    float sn = vsr_quat_norm(perp);                  /* sin th, full relative precision */
    if (!(sn > 0.0f)) return a;
    float tt = t * atan2f(sn, vsr_quat_dot(a, b));   /* th in [0, pi/2] */
    vsr_quat u = vsr_quat_normalize(perp);           /* rescales a subnormal tangent exactly */
    return vsr_quat_normalize(vsr_quat_add(vsr_quat_scale(a, cosf(tt)), vsr_quat_scale(u, sinf(tt))));
}

vsr_quat vsr_quat_slerp(vsr_quat a, vsr_quat b, float t)
{
    if (!vsr_quat_is_finite(a) || !vsr_quat_is_finite(b) || !isfinite(t)) return vsr_quat_identity();
    a = vsr_quat_normalize(a);
    b = vsr_quat_normalize(b);
    if (vsr_quat_dot(a, b) < 0.0f) b = vsr_quat_scale(b, -1.0f);    /* shorter arc */
    if (!(t >= 0.0f && t <= 1.0f)) return slerp_extrapolate(a, b, t);
    /* Angle between a and b on the 4-sphere, accurate when they nearly agree
     * (acos of the dot product is not). */
    float th = 2.0f * atan2f(vsr_quat_norm(vsr_quat_sub(a, b)), vsr_quat_norm(vsr_quat_add(a, b)));
    float wa, wb;
    if (th < SLERP_SERIES_MAX) {
        /* sin(k th)/sin(th) = k (1 + (1 - k^2) th^2 / 6 + O(th^4)) */
        float s = 1.0f - t, th2 = th * th * (1.0f / 6.0f);
        wa = s * (1.0f + (1.0f - s * s) * th2);
        wb = t * (1.0f + (1.0f - t * t) * th2);
    } else {
        float r = 1.0f / sinf(th);
        wa = sinf((1.0f - t) * th) * r;
        wb = sinf(t * th) * r;
    }
    return vsr_quat_normalize(vsr_quat_add(vsr_quat_scale(a, wa), vsr_quat_scale(b, wb)));
}

vsr_quat vsr_quat_nlerp(vsr_quat a, vsr_quat b, float t)
{
    /* The shorter arc from the sign of a.b; where the products under- or
     * overflow (inputs below about 2^-50 or above 2^64), or a and b are
     * nearly perpendicular, the sign comes from the unit inputs (fuzz
     * finding F14: it was lost there and nlerp took the longer arc). */
    float d = vsr_quat_dot(a, b);
    if (!(fabsf(d) >= 0x1p-100f && fabsf(d) <= FLT_MAX))
        d = vsr_quat_dot(vsr_quat_normalize(a), vsr_quat_normalize(b));
    if (d < 0.0f) b = vsr_quat_scale(b, -1.0f);
    vsr_quat q = vsr_quat_add(vsr_quat_scale(a, 1.0f - t), vsr_quat_scale(b, t));
    if (!vsr_quat_is_finite(q) || !(vsr_quat_norm(q) > 0.0f)) return vsr_quat_normalize(a);
    return vsr_quat_normalize(q);   /* rescales subnormal or huge sums exactly */
}

vsr_quat vsr_quat_interp_seed(vsr_quat u10, vsr_quat u20, float phi)
{
    vsr_quat u21 = vsr_quat_mul(vsr_quat_conj(u10), u20);   /* U20 = U10 U21 */
    vsr_vec3 v = vsr_quat_ve(u21);
    float nv = vsr_vec3_norm(v);
    if (!(nv > 0.0f) || !isfinite(nv) || !isfinite(phi)) return u10;
    /* phi in [0, phi21] (seed 4.5): clamped, so that rounding noise in a
     * near-identity U21 can never become a direction to extrapolate along. */
    float phi21 = atan2f(nv, u21.w);
    if (phi > phi21) phi = phi21;
    if (phi < 0.0f) phi = 0.0f;
    vsr_vec3 u = vsr_vec3_scale(vsr_vec3_normalize(v), sinf(phi));   /* u21_hat sin(phi) */
    return vsr_quat_mul(u10, vsr_quat_make(cosf(phi), u.x, u.y, u.z));
}
