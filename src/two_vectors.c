/* The shortest rotation between two directions. */
#include "versor/rotation.h"

vsr_quat vsr_quat_from_two_vectors(vsr_vec3 from, vsr_vec3 to)
{
    float nf = vsr_vec3_norm(from), nt = vsr_vec3_norm(to);
    if (!vsr_vec3_is_finite(from) || !vsr_vec3_is_finite(to) || !(nf > 0.0f) || !(nt > 0.0f))
        return vsr_quat_identity();
    vsr_vec3 f = vsr_vec3_scale(from, 1.0f / nf), t = vsr_vec3_scale(to, 1.0f / nt);
    float c = vsr_vec3_dot(f, t);
    vsr_vec3 v = vsr_vec3_cross(f, t);
    /* q ~ (1 + c, f x t). For obtuse angles 1 + c cancels; use the identity
     * 1 + c = |f x t|^2 / (1 - c) instead. */
    float vv = vsr_vec3_dot(v, v);
    float w = c >= 0.0f ? 1.0f + c : vv / (1.0f - c);
    if (vv + w * w < 1e-30f) {
        /* Antiparallel: rotate by pi about an axis perpendicular to f, built
         * from the basis axis least aligned with f. */
        float ax = fabsf(f.x), ay = fabsf(f.y), az = fabsf(f.z);
        vsr_vec3 e = (ax <= ay && ax <= az) ? vsr_vec3_make(1.0f, 0.0f, 0.0f)
                   : (ay <= az) ? vsr_vec3_make(0.0f, 1.0f, 0.0f) : vsr_vec3_make(0.0f, 0.0f, 1.0f);
        vsr_vec3 p = vsr_vec3_cross(f, e);
        p = vsr_vec3_scale(p, 1.0f / vsr_vec3_norm(p));
        return vsr_quat_make(0.0f, p.x, p.y, p.z);
    }
    return vsr_quat_normalize(vsr_quat_make(w, v.x, v.y, v.z));
}
