#include "vt.h"
#include "ref.h"

rq rq_of(vsr_quat q) { rq r = { q.w, q.x, q.y, q.z }; return r; }
rm rm_of(vsr_mat3 m)
{
    rm r;
    for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) r.m[i][j] = m.m[i][j];
    return r;
}
rv rv_of(vsr_vec3 v) { rv r = { v.x, v.y, v.z }; return r; }
vsr_quat rq_to_f(rq q) { return vsr_quat_make((float)q.w, (float)q.x, (float)q.y, (float)q.z); }
vsr_vec3 rv_to_f(rv v) { return vsr_vec3_make((float)v.x, (float)v.y, (float)v.z); }

rq rq_mul(rq p, rq q)
{
    rq r;
    r.w = p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z;
    r.x = p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y;
    r.y = p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z;
    r.z = p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x;
    return r;
}
rq rq_conj(rq q) { rq r = { q.w, -q.x, -q.y, -q.z }; return r; }
double rq_norm(rq q) { return sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }
rq rq_scale(rq q, double s) { rq r = { q.w * s, q.x * s, q.y * s, q.z * s }; return r; }
rq rq_normalize(rq q) { return rq_scale(q, 1.0 / rq_norm(q)); }
double rv_norm(rv v) { return sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

rv rq_rotate(rq u, rv v)
{
    rq p = { 0.0, v.x, v.y, v.z };
    rq r = rq_mul(rq_mul(u, p), rq_conj(u));
    rv o = { r.x, r.y, r.z };
    return o;
}

rm rq_to_mat(rq u)
{
    rm m;
    rv e[3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    for (int j = 0; j < 3; j++) {
        rv c = rq_rotate(u, e[j]);
        m.m[0][j] = c.x; m.m[1][j] = c.y; m.m[2][j] = c.z;
    }
    return m;
}

rq rm_to_quat(rm M)
{
    /* Largest of 4w^2 = 1+tr, 4x^2 = 1+2m00-tr, ... chosen first. */
    double t[4] = { 1 + M.m[0][0] + M.m[1][1] + M.m[2][2], 1 + M.m[0][0] - M.m[1][1] - M.m[2][2],
                    1 - M.m[0][0] + M.m[1][1] - M.m[2][2], 1 - M.m[0][0] - M.m[1][1] + M.m[2][2] };
    int k = 0;
    for (int i = 1; i < 4; i++) if (t[i] > t[k]) k = i;
    double s = 0.5 / sqrt(t[k]);
    double a = M.m[2][1] - M.m[1][2], b = M.m[0][2] - M.m[2][0], c = M.m[1][0] - M.m[0][1];
    double d = M.m[0][1] + M.m[1][0], e = M.m[0][2] + M.m[2][0], f = M.m[1][2] + M.m[2][1];
    rq q;
    switch (k) {
    case 0: q.w = t[0] * s; q.x = a * s; q.y = b * s; q.z = c * s; break;
    case 1: q.w = a * s; q.x = t[1] * s; q.y = d * s; q.z = e * s; break;
    case 2: q.w = b * s; q.x = d * s; q.y = t[2] * s; q.z = f * s; break;
    default: q.w = c * s; q.x = e * s; q.y = f * s; q.z = t[3] * s; break;
    }
    q = rq_normalize(q);
    return q.w < 0 ? rq_scale(q, -1.0) : q;
}

double rm_det(rm a)
{
    return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1])
         - a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0])
         + a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}

rm rm_nearest_rotation(rm m)
{
    /* Newton's polar iteration R <- (R + R^-T)/2 (converges quadratically). */
    for (int it = 0; it < 30; it++) {
        double d = rm_det(m);
        rm c;   /* cofactor matrix = det * R^-T */
        c.m[0][0] = m.m[1][1] * m.m[2][2] - m.m[1][2] * m.m[2][1];
        c.m[0][1] = m.m[1][2] * m.m[2][0] - m.m[1][0] * m.m[2][2];
        c.m[0][2] = m.m[1][0] * m.m[2][1] - m.m[1][1] * m.m[2][0];
        c.m[1][0] = m.m[0][2] * m.m[2][1] - m.m[0][1] * m.m[2][2];
        c.m[1][1] = m.m[0][0] * m.m[2][2] - m.m[0][2] * m.m[2][0];
        c.m[1][2] = m.m[0][1] * m.m[2][0] - m.m[0][0] * m.m[2][1];
        c.m[2][0] = m.m[0][1] * m.m[1][2] - m.m[0][2] * m.m[1][1];
        c.m[2][1] = m.m[0][2] * m.m[1][0] - m.m[0][0] * m.m[1][2];
        c.m[2][2] = m.m[0][0] * m.m[1][1] - m.m[0][1] * m.m[1][0];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) m.m[i][j] = 0.5 * (m.m[i][j] + c.m[i][j] / d);
    }
    return m;
}

/* The quaternion maximising tr(R(q)^T M) (the nearest rotation in the
 * Frobenius norm, for any M, det < 0 included): the eigenvector of the
 * largest eigenvalue of Davenport's symmetric K, found by cyclic Jacobi
 * rotations run to double rounding. */
rq rm_nearest_quat(rm M, double *gap)
{
    const double (*m)[3] = M.m;
    double a[4][4] = {
        { m[0][0] + m[1][1] + m[2][2], m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1] },
        { m[2][1] - m[1][2], m[0][0] - m[1][1] - m[2][2], m[0][1] + m[1][0], m[0][2] + m[2][0] },
        { m[0][2] - m[2][0], m[0][1] + m[1][0], m[1][1] - m[0][0] - m[2][2], m[1][2] + m[2][1] },
        { m[1][0] - m[0][1], m[0][2] + m[2][0], m[1][2] + m[2][1], m[2][2] - m[0][0] - m[1][1] } };
    double v[4][4] = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 }, { 0, 0, 0, 1 } };
    for (int sweep = 0; sweep < 50; sweep++) {
        double off = 0, all = 0;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) { all += a[i][j] * a[i][j]; if (i != j) off += a[i][j] * a[i][j]; }
        if (off <= 1e-34 * all) break;
        for (int p = 0; p < 4; p++)
            for (int q = p + 1; q < 4; q++) {
                if (a[p][q] == 0) continue;
                double th = 0.5 * atan2(2 * a[p][q], a[q][q] - a[p][p]);   /* zeroes a_pq */
                double c = cos(th), s = sin(th);
                for (int r = 0; r < 4; r++) {
                    double x = a[r][p], y = a[r][q];
                    a[r][p] = c * x - s * y; a[r][q] = s * x + c * y;
                }
                for (int r = 0; r < 4; r++) {
                    double x = a[p][r], y = a[q][r];
                    a[p][r] = c * x - s * y; a[q][r] = s * x + c * y;
                }
                for (int r = 0; r < 4; r++) {
                    double x = v[r][p], y = v[r][q];
                    v[r][p] = c * x - s * y; v[r][q] = s * x + c * y;
                }
            }
    }
    int b = 0;
    for (int i = 1; i < 4; i++) if (a[i][i] > a[b][b]) b = i;
    double second = -INFINITY, least = INFINITY;
    for (int i = 0; i < 4; i++) {
        if (i != b && a[i][i] > second) second = a[i][i];
        if (a[i][i] < least) least = a[i][i];
    }
    if (gap) *gap = a[b][b] > least ? (a[b][b] - second) / (a[b][b] - least) : 0.0;
    rq q = { v[0][b], v[1][b], v[2][b], v[3][b] };
    q = rq_normalize(q);
    return q.w < 0 ? rq_scale(q, -1.0) : q;
}

rq rv_to_quat(rv a)
{
    double n = rv_norm(a);
    if (n == 0.0) { rq i = { 1, 0, 0, 0 }; return i; }
    double s = sin(n / 2) / n;
    rq q = { cos(n / 2), a.x * s, a.y * s, a.z * s };
    return q;
}

rv rq_to_rotvec(rq u)
{
    u = rq_normalize(u);
    if (u.w < 0) u = rq_scale(u, -1.0);
    double nv = sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    rv z = { 0, 0, 0 };
    if (nv == 0.0) return z;
    double k = 2.0 * atan2(nv, u.w) / nv;
    rv a = { u.x * k, u.y * k, u.z * k };
    return a;
}

rq re_to_quat(double roll, double pitch, double yaw)
{
    rq qx = { cos(roll / 2), sin(roll / 2), 0, 0 };
    rq qy = { cos(pitch / 2), 0, sin(pitch / 2), 0 };
    rq qz = { cos(yaw / 2), 0, 0, sin(yaw / 2) };
    rq q = rq_mul(qz, rq_mul(qy, qx));
    return q.w < 0 ? rq_scale(q, -1.0) : q;
}

rq rq_slerp(rq a, rq b, double t)
{
    a = rq_normalize(a); b = rq_normalize(b);
    double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    if (d < 0) { b = rq_scale(b, -1.0); d = -d; }
    if (d > 1) d = 1;
    double th = acos(d);
    if (th < 1e-12) return a;
    double wa = sin((1 - t) * th) / sin(th), wb = sin(t * th) / sin(th);
    rq r = { wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z };
    return r;
}

double rq_angle_between(rq a, rq b)
{
    rq e = rq_mul(rq_conj(a), b);
    double nv = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    return 2.0 * atan2(nv, fabs(e.w));
}

vsr_quat draw_unit_quat(vt_rng *r)
{
    rq q = { vt_rng_normal(r), vt_rng_normal(r), vt_rng_normal(r), vt_rng_normal(r) };
    q = rq_normalize(q);
    return rq_to_f(q);
}

vsr_quat draw_quat(vt_rng *r, double s)
{
    return vsr_quat_make((float)vt_rng_uniform(r, -s, s), (float)vt_rng_uniform(r, -s, s),
                         (float)vt_rng_uniform(r, -s, s), (float)vt_rng_uniform(r, -s, s));
}

vsr_vec3 draw_vec3(vt_rng *r, double s)
{
    return vsr_vec3_make((float)vt_rng_uniform(r, -s, s), (float)vt_rng_uniform(r, -s, s),
                         (float)vt_rng_uniform(r, -s, s));
}

vsr_vec3 draw_unit_vec3(vt_rng *r)
{
    rv v = { vt_rng_normal(r), vt_rng_normal(r), vt_rng_normal(r) };
    double n = rv_norm(v);
    v.x /= n; v.y /= n; v.z /= n;
    return rv_to_f(v);
}

double rq_dist_sign(vsr_quat q, rq ref)
{
    double dp = 0, dm = 0;
    double a[4] = { q.w, q.x, q.y, q.z }, b[4] = { ref.w, ref.x, ref.y, ref.z };
    for (int i = 0; i < 4; i++) {
        if (fabs(a[i] - b[i]) > dp) dp = fabs(a[i] - b[i]);
        if (fabs(a[i] + b[i]) > dm) dm = fabs(a[i] + b[i]);
    }
    return dp < dm ? dp : dm;
}

double rv_dist(vsr_vec3 a, rv b)
{
    double dx = fabs(a.x - b.x), dy = fabs(a.y - b.y), dz = fabs(a.z - b.z);
    return dx > dy ? (dx > dz ? dx : dz) : (dy > dz ? dy : dz);
}

void ref_worst(double *w, double e) { if (!(e <= *w)) *w = e; }
