/* Double-precision port of the documented vsr_att CONING2 / RECON_CUBIC
 * algorithm (see reference.h; the formulas of docs/coning.md and att.h). */
#include <math.h>
#include <string.h>
#include "reference.h"

#define RECON_RATIO 8.0

void vsr_ref_init(vsr_ref *r, vsr_dquat q_init, int fd)
{
    memset(r, 0, sizeof *r);
    r->fd = fd;
    r->q = vsr_dq_normalize(q_init);
}

const char *vsr_ref_method_name(const vsr_ref *r)
{
    return r->fd ? "coning2(dtheta)" : "coning2(cubic-rate-recon)";
}

static vsr_dvec3 vmad(vsr_dvec3 a, vsr_dvec3 b, double k) { return vsr_dv_add(a, vsr_dv_scale(b, k)); }
static vsr_dvec3 coning2(vsr_dvec3 a, vsr_dvec3 b) { return vmad(vsr_dv_add(a, b), vsr_dv_cross(a, b), 2.0 / 3.0); }
static vsr_dvec3 compose2(vsr_dvec3 a, vsr_dvec3 b) { return vmad(vsr_dv_add(a, b), vsr_dv_cross(a, b), 0.5); }

static vsr_dvec3 open_phi(const vsr_ref *r) { return r->n_dth ? r->dth0 : vsr_dv(0.0, 0.0, 0.0); }

static void feed(vsr_ref *r, vsr_dvec3 d)
{
    if (r->n_dth == 0) { r->dth0 = d; r->n_dth = 1; }
    else {
        r->q = vsr_dq_normalize(vsr_dq_mul(r->q, vsr_dq_from_rotvec(coning2(r->dth0, d))));
        r->n_dth = 0;
    }
    r->phi_pend = open_phi(r);
    r->pend = r->n_dth != 0;
}

static int ratio_ok(double x) { return x >= 1.0 / RECON_RATIO && x <= RECON_RATIO; }

/* Integral over [t_b, t_c] (length h) of the polynomial through b, c and,
 * when given, a (p h before b) and d (r h after c). */
static vsr_dvec3 interval_integral(const vsr_dvec3 *a, vsr_dvec3 b, vsr_dvec3 c, const vsr_dvec3 *d,
                                   double h, double p, double rr)
{
    vsr_dvec3 d1bc = vsr_dv_sub(c, b);
    vsr_dvec3 in = vsr_dv_scale(vsr_dv_add(b, c), 0.5);
    vsr_dvec3 d2abc = vsr_dv(0, 0, 0), d2bcd = vsr_dv(0, 0, 0);
    if (a) d2abc = vsr_dv_scale(vsr_dv_sub(d1bc, vsr_dv_scale(vsr_dv_sub(b, *a), 1.0 / p)), 1.0 / (1.0 + p));
    if (d) d2bcd = vsr_dv_scale(vsr_dv_sub(vsr_dv_scale(vsr_dv_sub(*d, c), 1.0 / rr), d1bc), 1.0 / (1.0 + rr));
    if (a && d) {
        vsr_dvec3 d3 = vsr_dv_scale(vsr_dv_sub(d2bcd, d2abc), 1.0 / (1.0 + p + rr));
        in = vmad(vmad(in, d2abc, -1.0 / 6.0), d3, -(1.0 / 12.0 + p / 6.0));
    } else if (a) in = vmad(in, d2abc, -1.0 / 6.0);
    else if (d) in = vmad(in, d2bcd, -1.0 / 6.0);
    return vsr_dv_scale(in, h);
}

static vsr_dvec3 newest_interval(const vsr_ref *r)
{
    double h = r->dt[2];
    if (r->n_rate >= 3) {
        double p = r->dt[1] / h;
        if (ratio_ok(p)) return interval_integral(&r->w[1], r->w[2], r->w[3], NULL, h, p, 1.0);
    }
    return interval_integral(NULL, r->w[2], r->w[3], NULL, h, 1.0, 1.0);
}

static int cubic_final(const vsr_ref *r, vsr_dvec3 *out)
{
    if (r->n_rate < 3) return 0;
    double h = r->dt[1], rr = r->dt[2] / h, p = 1.0;
    const vsr_dvec3 *d = ratio_ok(rr) ? &r->w[3] : NULL, *a = NULL;
    if (r->n_rate >= 4) { p = r->dt[0] / h; if (ratio_ok(p)) a = &r->w[0]; }
    if (!d) rr = 1.0;
    *out = interval_integral(a, r->w[1], r->w[2], d, h, p, rr);
    return 1;
}

/* Integral over [t0, t1] of the quadratic through the samples at t1, t2, t3
 * (h1 = t1 - t0, h2 = t2 - t1, h3 = t3 - t2): the first interval, which has
 * no sample at its start, extrapolated back (Lagrange weights). */
static vsr_dvec3 first_interval(const vsr_dvec3 *w1, const vsr_dvec3 *w2, const vsr_dvec3 *w3, double h1, double h2, double h3)
{
    double x1 = 0.0, x2 = h2, x3 = h2 + h3, a = -h1, b = 0.0;   /* nodes and limits, origin at t1 */
    /* integral of (x - p)(x - q) from a to b */
#define IPQ(p, q) ((b * b * b - a * a * a) / 3.0 - ((p) + (q)) * (b * b - a * a) / 2.0 + (p) * (q) * (b - a))
    double c1 = IPQ(x2, x3) / ((x1 - x2) * (x1 - x3));
    double c2 = IPQ(x1, x3) / ((x2 - x1) * (x2 - x3));
    double c3 = IPQ(x1, x2) / ((x3 - x1) * (x3 - x2));
#undef IPQ
    return vsr_dv_add(vsr_dv_add(vsr_dv_scale(*w1, c1), vsr_dv_scale(*w2, c2)), vsr_dv_scale(*w3, c3));
}

static void add_rate(vsr_ref *r, vsr_dvec3 w, double dt)
{
    if (!(dt > 0.0)) return;
    r->w[0] = r->w[1]; r->w[1] = r->w[2]; r->w[2] = r->w[3]; r->w[3] = w;
    r->dt[0] = r->dt[1]; r->dt[1] = r->dt[2]; r->dt[2] = dt;
    if (r->n_rate < 4) r->n_rate++;
    if (r->n_rate == 1) { r->phi_pend = vsr_dv_scale(w, dt); r->pend = 1; return; }
    if (r->n_rate == 2) {
        /* provisional only: first interval by the line through samples 1, 2 */
        vsr_dvec3 first = vsr_dv_scale(vmad(r->w[2], vsr_dv_sub(r->w[2], r->w[3]), 0.5 * r->dt[1] / r->dt[2]), r->dt[1]);
        r->phi_pend = compose2(first, interval_integral(NULL, r->w[2], r->w[3], NULL, dt, 1.0, 1.0));
        r->pend = 1;
        return;
    }
    if (r->n_rate == 3) feed(r, first_interval(&r->w[1], &r->w[2], &r->w[3], r->dt[0], r->dt[1], r->dt[2]));
    vsr_dvec3 fin;
    if (cubic_final(r, &fin)) feed(r, fin);
    r->phi_pend = compose2(open_phi(r), newest_interval(r));
    r->pend = 1;
}

void vsr_ref_add_ideal(vsr_ref *r, vsr_dvec3 omega_b, vsr_dvec3 dtheta_b, double dt)
{
    r->samples++;
    if (r->fd) feed(r, dtheta_b);
    else add_rate(r, omega_b, dt);
}

void vsr_ref_add_wire(vsr_ref *r, const vsr_can_ids *ids, const vsr_can_frame *f, size_t n, double dt)
{
    r->samples++;
    for (size_t i = 0; i < n; i++) {
        vsr_can_msg m;
        if (vsr_can_decode(ids, &f[i], &m) != VSR_CAN_OK) { r->undecodable++; continue; }
        if (r->fd && m.type == VSR_CAN_MSG_FD)
            feed(r, vsr_dv(m.fd.dtheta_b.x, m.fd.dtheta_b.y, m.fd.dtheta_b.z));
        else if (!r->fd && m.type == VSR_CAN_MSG_GYRO)
            add_rate(r, vsr_dv(m.v.x, m.v.y, m.v.z), dt);
    }
}

vsr_dquat vsr_ref_get(const vsr_ref *r)
{
    if (!r->pend) return r->q;
    return vsr_dq_normalize(vsr_dq_mul(r->q, vsr_dq_from_rotvec(r->phi_pend)));
}
