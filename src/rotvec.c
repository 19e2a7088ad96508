/* The rotation-vector transform Q and its inverse (seed 4.3), and axis-angle. */
#include "versor/rotation.h"

/* Below this |a| the series for cos(|a|/2) and sin(|a|/2)/|a| are exact to
 * float precision (the first omitted terms are < 2e-8 relative). */
#define ROTVEC_SERIES_MAX 0.3f

vsr_quat vsr_quat_from_rotvec(vsr_vec3 a)
{
    float n = vsr_vec3_norm(a);
    if (!vsr_vec3_is_finite(a) || !isfinite(n)) return vsr_quat_identity();   /* |a| > FLT_MAX too */
    float c, f;                         /* q = (c, f a): c = cos(n/2), f = sin(n/2)/n */
    if (n < ROTVEC_SERIES_MAX) {
        float n2 = n * n;
        c = 1.0f - n2 * (1.0f / 8.0f) + n2 * n2 * (1.0f / 384.0f);
        f = 0.5f - n2 * (1.0f / 48.0f) + n2 * n2 * (1.0f / 3840.0f);
    } else {
        c = cosf(0.5f * n);
        f = sinf(0.5f * n) / n;
    }
    return vsr_quat_make(c, f * a.x, f * a.y, f * a.z);
}

vsr_vec3 vsr_quat_to_rotvec(vsr_quat u)
{
    if (!vsr_quat_is_finite(u) || !(vsr_quat_norm(u) > 0.0f)) return vsr_vec3_make(0.0f, 0.0f, 0.0f);
    u = vsr_quat_normalize(u);
    if (u.w < 0.0f) u = vsr_quat_scale(u, -1.0f);   /* q and -q: take the short way, angle <= pi */
    vsr_vec3 v = vsr_quat_ve(u);
    float nv = vsr_vec3_norm(v);
    if (!(nv > 0.0f)) return vsr_vec3_make(0.0f, 0.0f, 0.0f);
    /* angle/nv = 2 atan(x)/(x w), x = nv/w; series where atan2f(nv, w)/nv would
     * meet subnormals. */
    float k;
    if (nv < 1e-3f * u.w) {
        float x = nv / u.w;
        k = (2.0f / u.w) * (1.0f - x * x * (1.0f / 3.0f));
    } else {
        k = 2.0f * atan2f(nv, u.w) / nv;
    }
    return vsr_vec3_scale(v, k);
}

vsr_quat vsr_quat_from_axis_angle(vsr_vec3 axis, float angle)
{
    vsr_vec3 u = vsr_vec3_normalize(axis);   /* any length, subnormal to FLT_MAX */
    if (!isfinite(angle) || !(vsr_vec3_dot(u, u) > 0.0f)) return vsr_quat_identity();
    float h = 0.5f * angle;
    u = vsr_vec3_scale(u, sinf(h));
    return vsr_quat_make(cosf(h), u.x, u.y, u.z);
}
