/* Scenario truth generation in double precision (see scenario.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "rng.h"
#include "scenario.h"

#define MAX_TERMS 16
#define TUMBLE_STEP_S 1e-3  /* RK4 step of the tumble (|omega_T| h ~ 1e-3: error ~1e-15 a step) */

struct vsr_scn {
    vsr_scn_config c;
    uint64_t n, k;
    uint64_t period_us;        /* nominal, for t_{-1} */
    uint64_t k2, t2_us;        /* rate change: the last sample at rate_hz, and its time (k2 0: none) */
    /* tumble: omega_T,i(t) = sum_j amp[i][j] sin(w[i][j] t + ph[i][j]) */
    int terms;
    double amp[3][MAX_TERMS], w[3][MAX_TERMS], ph[3][MAX_TERMS];
    vsr_dquat q_t;             /* tumble part q_T at t_prev (numerically integrated) */
    double t_prev;
    vsr_dquat q_first, q_init;
    int has_q_first;
    /* replay */
    size_t rows;
    double *col;               /* rows x 14: t, gyro3, acc3, mag3, q4 */
    int has_mag_col, has_q_col;
};

void vsr_scn_config_default(vsr_scn_config *c)
{
    memset(c, 0, sizeof *c);
    c->kind = VSR_SCN_CONING;
    c->duration_s = 10.0;
    c->rate_hz = 1000.0;
    c->q0 = vsr_dq_from_axis_angle(vsr_dv(1.0, 2.0, 3.0), 130.0 * M_PI / 180.0);
    c->cone_half_angle = 1.0 * M_PI / 180.0;
    c->cone_freq_hz = 10.0123;
    c->cone_phase = 0.3;
    c->omega_const = vsr_dv(0.3, -0.2, 0.5);
    c->tumble_rms = 1.0;
    c->tumble_fmin_hz = 0.05;
    c->tumble_fmax_hz = 1.0;
    c->tumble_terms = 4;
    c->seed = 1;
    c->mag_n = vsr_dv(18.5, 1.0, 45.5); /* roughly central Europe, NED, uT */
    c->replay_truth_enu = 1;
}

static const char *const kind_names[] = { "static", "constant", "coning", "tumble", "mixed", "replay" };

int vsr_scn_kind_parse(const char *name)
{
    for (int i = 0; i < (int)(sizeof kind_names / sizeof kind_names[0]); i++)
        if (strcmp(name, kind_names[i]) == 0) return i;
    return -1;
}

const char *vsr_scn_kind_name(vsr_scn_kind k)
{
    return (unsigned)k < sizeof kind_names / sizeof kind_names[0] ? kind_names[k] : "?";
}

/* ---- the cone (docs/coning.md): q_C(t) = [c, 0, s cos(th), s sin(th)], th = Omega t + phi0 */

static vsr_dquat cone_q(const vsr_scn_config *c, double t)
{
    double th = 2.0 * M_PI * c->cone_freq_hz * t + c->cone_phase;
    double s = sin(0.5 * c->cone_half_angle), co = cos(0.5 * c->cone_half_angle);
    return vsr_dq(co, 0.0, s * cos(th), s * sin(th));
}

static vsr_dvec3 cone_omega(const vsr_scn_config *c, double t)
{
    double om = 2.0 * M_PI * c->cone_freq_hz, th = om * t + c->cone_phase;
    double s = sin(0.5 * c->cone_half_angle), sa = sin(c->cone_half_angle);
    return vsr_dv(-2.0 * om * s * s, -om * sa * sin(th), om * sa * cos(th));
}

/* Exact integral of the cone's body rate over [a, b]. */
static vsr_dvec3 cone_dtheta(const vsr_scn_config *c, double a, double b)
{
    double om = 2.0 * M_PI * c->cone_freq_hz, h = b - a;
    double s = sin(0.5 * c->cone_half_angle), sa = sin(c->cone_half_angle);
    double mid = om * (a + 0.5 * h) + c->cone_phase, sh = sin(0.5 * om * h);
    return vsr_dv(-2.0 * om * s * s * h, -2.0 * sa * sh * sin(mid), 2.0 * sa * sh * cos(mid));
}

/* ---- the tumble: omega_T analytic, q_T integrated */

static vsr_dvec3 tumble_omega(const vsr_scn *s, double t)
{
    double v[3];
    for (int i = 0; i < 3; i++) {
        double acc = 0.0;
        for (int j = 0; j < s->terms; j++) acc += s->amp[i][j] * sin(s->w[i][j] * t + s->ph[i][j]);
        v[i] = acc;
    }
    return vsr_dv(v[0], v[1], v[2]);
}

/* Exact integral of omega_T over [a, b]: cos A - cos B = 2 sin((A+B)/2) sin((B-A)/2). */
static vsr_dvec3 tumble_dtheta(const vsr_scn *s, double a, double b)
{
    double v[3];
    for (int i = 0; i < 3; i++) {
        double acc = 0.0;
        for (int j = 0; j < s->terms; j++) {
            double w = s->w[i][j];
            double A = w * a + s->ph[i][j], B = w * b + s->ph[i][j];
            acc += s->amp[i][j] / w * 2.0 * sin(0.5 * (A + B)) * sin(0.5 * (B - A));
        }
        v[i] = acc;
    }
    return vsr_dv(v[0], v[1], v[2]);
}

/* One RK4 step of dq/dt = 1/2 q omega_T(t) from t to t + h (h may be negative). */
static vsr_dquat tumble_rk4(const vsr_scn *s, vsr_dquat q, double t, double h)
{
    vsr_dvec3 w_mid = tumble_omega(s, t + 0.5 * h);
    vsr_dquat k1 = vsr_dq_deriv(q, tumble_omega(s, t));
    vsr_dquat k2 = vsr_dq_deriv(vsr_dq_add(q, vsr_dq_scale(k1, 0.5 * h)), w_mid);
    vsr_dquat k3 = vsr_dq_deriv(vsr_dq_add(q, vsr_dq_scale(k2, 0.5 * h)), w_mid);
    vsr_dquat k4 = vsr_dq_deriv(vsr_dq_add(q, vsr_dq_scale(k3, h)), tumble_omega(s, t + h));
    vsr_dquat d = vsr_dq_add(vsr_dq_add(k1, vsr_dq_scale(k2, 2.0)), vsr_dq_add(vsr_dq_scale(k3, 2.0), k4));
    return vsr_dq_normalize(vsr_dq_add(q, vsr_dq_scale(d, h / 6.0)));
}

static int has_tumble(const vsr_scn *s) { return s->c.kind == VSR_SCN_TUMBLE || s->c.kind == VSR_SCN_MIXED; }

/* q_{a,b}(t) of the moving part given q_T(t) (ignored without a tumble). */
static vsr_dquat motion_q(const vsr_scn *s, double t, vsr_dquat q_t)
{
    const vsr_scn_config *c = &s->c;
    switch (c->kind) {
    case VSR_SCN_STATIC: return vsr_dq_identity();
    case VSR_SCN_CONSTANT: return vsr_dq_from_rotvec(vsr_dv_scale(c->omega_const, t));
    case VSR_SCN_CONING: return cone_q(c, t);
    case VSR_SCN_TUMBLE: return q_t;
    case VSR_SCN_MIXED: return vsr_dq_mul(q_t, cone_q(c, t));
    default: return vsr_dq_identity();
    }
}

int vsr_scn_omega(const vsr_scn *s, double t, vsr_dvec3 *omega_b)
{
    const vsr_scn_config *c = &s->c;
    switch (c->kind) {
    case VSR_SCN_STATIC: *omega_b = vsr_dv(0.0, 0.0, 0.0); return 1;
    case VSR_SCN_CONSTANT: *omega_b = c->omega_const; return 1;
    case VSR_SCN_CONING: *omega_b = cone_omega(c, t); return 1;
    case VSR_SCN_TUMBLE: *omega_b = tumble_omega(s, t); return 1;
    case VSR_SCN_MIXED: /* q = q_T q_C: omega_b = q_C^-1 omega_T q_C + omega_C */
        *omega_b = vsr_dv_add(vsr_dq_rotate_inv(cone_q(c, t), tumble_omega(s, t)), cone_omega(c, t));
        return 1;
    default: return 0;
    }
}

static vsr_dvec3 specific_force(vsr_dquat q_nb)
{
    return vsr_dq_rotate_inv(q_nb, vsr_dv(0.0, 0.0, -VSR_GRAVITY));
}

/* Gauss-Legendre 5-point integral of omega_b over [a, b] (mixed scenario). */
static vsr_dvec3 gl5_omega(const vsr_scn *s, double a, double b)
{
    static const double x[5] = { -0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640 };
    static const double wt[5] = { 0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891 };
    double m = 0.5 * (a + b), r = 0.5 * (b - a);
    vsr_dvec3 acc = vsr_dv(0.0, 0.0, 0.0);
    for (int i = 0; i < 5; i++) {
        vsr_dvec3 w;
        vsr_scn_omega(s, m + r * x[i], &w);
        acc = vsr_dv_add(acc, vsr_dv_scale(w, wt[i]));
    }
    return vsr_dv_scale(acc, r);
}

/* ---- replay CSV */

enum { C_T, C_GX, C_GY, C_GZ, C_AX, C_AY, C_AZ, C_MX, C_MY, C_MZ, C_QW, C_QX, C_QY, C_QZ, C_N };

/* Column names accepted: time exactly "t_s", "t", "time" or "time_s"; the
 * others by prefix, so the BROAD export's "gyr_x_rad_s" matches "gyr_x". */
static int column_of(const char *name)
{
    static const char *const times[] = { "t_s", "t", "time", "time_s" };
    static const struct { const char *prefix; int col; } map[] = {
        { "gyr_x", C_GX }, { "gyr_y", C_GY }, { "gyr_z", C_GZ },
        { "gyro_x", C_GX }, { "gyro_y", C_GY }, { "gyro_z", C_GZ },
        { "acc_x", C_AX }, { "acc_y", C_AY }, { "acc_z", C_AZ },
        { "mag_x", C_MX }, { "mag_y", C_MY }, { "mag_z", C_MZ },
        { "q_w", C_QW }, { "q_x", C_QX }, { "q_y", C_QY }, { "q_z", C_QZ },
    };
    for (size_t i = 0; i < sizeof times / sizeof times[0]; i++)
        if (strcmp(name, times[i]) == 0) return C_T;
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (strncmp(name, map[i].prefix, strlen(map[i].prefix)) == 0) return map[i].col;
    return -1;
}

static int replay_load(vsr_scn *s, char *err, size_t errlen)
{
    FILE *f = fopen(s->c.replay_path, "r");
    if (!f) { snprintf(err, errlen, "replay: cannot open %s: %s", s->c.replay_path, strerror(errno)); return -1; }
    char line[4096];
    int map[64];
    int ncols = 0, seen[C_N] = { 0 };
    if (!fgets(line, sizeof line, f)) { fclose(f); snprintf(err, errlen, "replay: empty file"); return -1; }
    for (char *tok = strtok(line, ",\r\n"); tok && ncols < 64; tok = strtok(NULL, ",\r\n")) {
        while (*tok == ' ') tok++;
        int c = column_of(tok);
        if (c >= 0 && seen[c]) c = -1;
        if (c >= 0) seen[c] = 1;
        map[ncols++] = c;
    }
    for (int c = C_T; c <= C_AZ; c++)
        if (!seen[c]) { fclose(f); snprintf(err, errlen, "replay: missing column (need time, gyr_x..z, acc_x..z)"); return -1; }
    s->has_mag_col = seen[C_MX] && seen[C_MY] && seen[C_MZ];
    s->has_q_col = seen[C_QW] && seen[C_QX] && seen[C_QY] && seen[C_QZ];
    size_t cap = 1024;
    s->col = malloc(cap * C_N * sizeof(double));
    s->rows = 0;
    while (s->col && fgets(line, sizeof line, f)) {
        if (line[0] == '\n' || line[0] == '\r' || line[0] == '#') continue;
        if (s->rows == cap) {
            cap *= 2;
            double *p = realloc(s->col, cap * C_N * sizeof(double));
            if (!p) { free(s->col); s->col = NULL; break; }
            s->col = p;
        }
        double *r = s->col + s->rows * C_N;
        for (int c = 0; c < C_N; c++) r[c] = NAN;
        char *p = line;
        for (int i = 0; i < ncols; i++) {
            char *end;
            double v = strtod(p, &end);
            if (end == p) v = NAN; /* empty or "NaN" spelled oddly */
            if (map[i] >= 0) r[map[i]] = v;
            p = strchr(end, ',');
            if (!p) break;
            p++;
        }
        if (!isfinite(r[C_T])) continue;
        s->rows++;
    }
    fclose(f);
    if (!s->col) { snprintf(err, errlen, "replay: out of memory"); return -1; }
    if (s->rows < 2) { snprintf(err, errlen, "replay: fewer than 2 rows"); return -1; }
    return 0;
}

static vsr_dquat replay_truth(const vsr_scn *s, size_t i, int *ok)
{
    const double *r = s->col + i * C_N;
    *ok = s->has_q_col && isfinite(r[C_QW]) && isfinite(r[C_QX]) && isfinite(r[C_QY]) && isfinite(r[C_QZ]);
    if (!*ok) return vsr_dq_identity();
    vsr_dquat q = vsr_dq_normalize(vsr_dq(r[C_QW], r[C_QX], r[C_QY], r[C_QZ]));
    if (s->c.replay_truth_enu) {
        /* ENU -> NED is the rotation by pi about (1,1,0)/sqrt2: x_n = y_e, y_n = x_e, z_n = -z_e. */
        vsr_dquat q_ned_enu = vsr_dq(0.0, M_SQRT1_2, M_SQRT1_2, 0.0);
        q = vsr_dq_mul(q_ned_enu, q);
    }
    if (q.w < 0.0) q = vsr_dq_scale(q, -1.0);
    return q;
}

/* ---- open / next */

/* A rate change is asked for: rate2_hz anything but 0 (NaN too). */
static int rate_change_set(const vsr_scn_config *c)
{
    return c->rate2_hz < 0.0 || !(c->rate2_hz <= 0.0);
}

static uint64_t t_us_of(const vsr_scn *s, uint64_t k)
{
    if (s->k2 == 0 || k <= s->k2) return (uint64_t)llround((double)k * 1e6 / s->c.rate_hz);
    return s->t2_us + (uint64_t)llround((double)(k - s->k2) * 1e6 / s->c.rate2_hz);
}

vsr_scn *vsr_scn_open(const vsr_scn_config *c, char *err, size_t errlen)
{
    vsr_scn *s = calloc(1, sizeof *s);
    if (!s) { snprintf(err, errlen, "out of memory"); return NULL; }
    s->c = *c;
    s->c.q0 = vsr_dq_normalize(c->q0);
    if (c->kind == VSR_SCN_REPLAY) {
        if (rate_change_set(c)) {
            snprintf(err, errlen, "a rate change is for synthetic scenarios (a replay has the file's times)");
            vsr_scn_close(s);
            return NULL;
        }
        if (replay_load(s, err, errlen) != 0) { vsr_scn_close(s); return NULL; }
        s->n = s->rows;
        double t0 = s->col[C_T];
        if (c->duration_s > 0.0) {
            uint64_t n = 0;
            while (n < s->rows && s->col[n * C_N + C_T] - t0 < c->duration_s) n++;
            s->n = n;
        }
        s->period_us = (uint64_t)llround((s->col[C_N + C_T] - t0) * 1e6);
        s->has_q_first = 0;
        s->q_first = replay_truth(s, 0, &s->has_q_first);
        return s;
    }
    if (!(c->rate_hz > 0.0) || !(c->duration_s > 0.0)) { snprintf(err, errlen, "rate and duration must be > 0"); vsr_scn_close(s); return NULL; }
    s->n = (uint64_t)llround(c->duration_s * c->rate_hz);
    s->period_us = t_us_of(s, 1);
    if (s->period_us == 0) { snprintf(err, errlen, "rate above 1 MHz"); vsr_scn_close(s); return NULL; }
    if (rate_change_set(c)) {
        if (!(c->rate2_hz > 0.0 && c->rate2_hz <= 1e6 && c->rate2_at_s > 0.0 && c->rate2_at_s < c->duration_s)) {
            snprintf(err, errlen, "rate change: rate2 must be in (0, 1 MHz] and its time inside the duration");
            vsr_scn_close(s);
            return NULL;
        }
        s->k2 = (uint64_t)llround(c->rate2_at_s * c->rate_hz);
        if (s->k2 == 0) s->k2 = 1;
        s->t2_us = t_us_of(s, s->k2);
        s->n = s->k2 + 1u + (uint64_t)llround((c->duration_s - (double)s->t2_us * 1e-6) * c->rate2_hz);
    }
    if (has_tumble(s)) {
        vsr_rng r;
        vsr_rng_seed(&r, c->seed ^ 0x7475626d626c65ULL);
        s->terms = c->tumble_terms < 1 ? 1 : c->tumble_terms > MAX_TERMS ? MAX_TERMS : c->tumble_terms;
        double a = c->tumble_rms * sqrt(2.0 / s->terms); /* rms of sum of equal-amplitude sines */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < s->terms; j++) {
                s->amp[i][j] = a * (vsr_rng_bernoulli(&r, 0.5) ? 1.0 : -1.0);
                s->w[i][j] = 2.0 * M_PI * vsr_rng_range(&r, c->tumble_fmin_hz, c->tumble_fmax_hz);
                s->ph[i][j] = vsr_rng_range(&r, 0.0, 2.0 * M_PI);
            }
    }
    /* Start at t_{-1}; the tumble starts at identity at t = 0, so integrate back one period. */
    s->t_prev = -(double)s->period_us * 1e-6;
    s->q_t = vsr_dq_identity();
    if (has_tumble(s)) {
        int n = (int)ceil(-s->t_prev / TUMBLE_STEP_S);
        double h = s->t_prev / n;
        for (int i = 0; i < n; i++) s->q_t = tumble_rk4(s, s->q_t, i * h, h);
    }
    s->q_first = vsr_dq_mul(s->c.q0, motion_q(s, 0.0, vsr_dq_identity()));
    s->has_q_first = 1;
    s->q_init = vsr_dq_normalize(vsr_dq_mul(s->c.q0, motion_q(s, s->t_prev, s->q_t)));
    return s;
}

void vsr_scn_close(vsr_scn *s)
{
    if (!s) return;
    free(s->col);
    free(s);
}

uint64_t vsr_scn_count(const vsr_scn *s) { return s->n; }

int vsr_scn_q_first(const vsr_scn *s, vsr_dquat *q_nb) { *q_nb = s->q_first; return s->has_q_first; }

int vsr_scn_q_init(const vsr_scn *s, vsr_dquat *q_nb)
{
    if (s->c.kind == VSR_SCN_REPLAY) { *q_nb = s->q_first; return 0; }
    *q_nb = s->q_init;
    return 1;
}

double vsr_scn_rate(const vsr_scn *s)
{
    return s->c.kind == VSR_SCN_REPLAY ? 1e6 / (double)s->period_us : s->c.rate_hz;
}

static int replay_next(vsr_scn *s, vsr_scn_sample *o)
{
    size_t i = (size_t)s->k;
    const double *r = s->col + i * C_N;
    double t0 = s->col[C_T];
    memset(o, 0, sizeof *o);
    o->k = s->k;
    o->t_us = (uint64_t)llround((r[C_T] - t0) * 1e6);
    o->t = (double)o->t_us * 1e-6;
    o->dt = i == 0 ? (double)s->period_us * 1e-6 : o->t - (double)llround((r[C_T - C_N] - t0) * 1e6) * 1e-6;
    o->gyro_b = vsr_dv(r[C_GX], r[C_GY], r[C_GZ]);
    o->omega_b = o->gyro_b;
    o->f_b = vsr_dv(r[C_AX], r[C_AY], r[C_AZ]);
    o->dtheta_b = vsr_dv_scale(o->gyro_b, o->dt);
    o->dv_b = vsr_dv_scale(o->f_b, o->dt);
    o->has_mag = s->has_mag_col && isfinite(r[C_MX]) && isfinite(r[C_MY]) && isfinite(r[C_MZ]);
    if (o->has_mag) o->mag_b = vsr_dv(r[C_MX], r[C_MY], r[C_MZ]);
    o->q_nb = replay_truth(s, i, &o->has_truth);
    s->k++;
    return 1;
}

/* Gauss-Legendre 5-point nodes and weights on [-1, 1]. */
static const double gl_x[5] = { -0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640 };
static const double gl_w[5] = { 0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891 };

int vsr_scn_next(vsr_scn *s, vsr_scn_sample *o)
{
    if (s->k >= s->n) return 0;
    if (s->c.kind == VSR_SCN_REPLAY) return replay_next(s, o);
    const vsr_scn_config *c = &s->c;
    uint64_t t_us = t_us_of(s, s->k);
    double a = s->t_prev, b = (double)t_us * 1e-6, h = b - a;
    /* q_T at b: RK4 on sub-steps of at most TUMBLE_STEP_S (the tumble is slow) */
    vsr_dquat q_t = s->q_t;
    if (has_tumble(s)) {
        int n = (int)ceil(h / TUMBLE_STEP_S);
        for (int i = 0; i < n; i++) {
            double t0 = a + h * i / n, t1 = (i + 1 == n) ? b : a + h * (i + 1) / n;
            q_t = tumble_rk4(s, q_t, t0, t1 - t0);
        }
    }
    /* dv = integral of f_b over [a, b], Gauss-Legendre 5 (degree 9); the tumble
     * part at each node by one RK4 step from a. */
    vsr_dvec3 dv = vsr_dv(0.0, 0.0, 0.0);
    double m = 0.5 * (a + b), r = 0.5 * h;
    for (int i = 0; i < 5; i++) {
        double t = m + r * gl_x[i];
        vsr_dquat qt = has_tumble(s) ? tumble_rk4(s, s->q_t, a, t - a) : q_t;
        vsr_dvec3 f = specific_force(vsr_dq_mul(c->q0, motion_q(s, t, qt)));
        dv = vsr_dv_add(dv, vsr_dv_scale(f, gl_w[i] * r));
    }
    memset(o, 0, sizeof *o);
    o->k = s->k;
    o->t_us = t_us;
    o->t = b;
    o->dt = h;
    o->has_truth = 1;
    o->q_nb = vsr_dq_normalize(vsr_dq_mul(c->q0, motion_q(s, b, q_t)));
    if (o->q_nb.w < 0.0) o->q_nb = vsr_dq_scale(o->q_nb, -1.0);
    vsr_scn_omega(s, b, &o->omega_b);
    o->gyro_b = o->omega_b;
    o->f_b = specific_force(o->q_nb);
    o->dv_b = dv;
    switch (c->kind) {
    case VSR_SCN_STATIC: o->dtheta_b = vsr_dv(0.0, 0.0, 0.0); break;
    case VSR_SCN_CONSTANT: o->dtheta_b = vsr_dv_scale(c->omega_const, h); break;
    case VSR_SCN_CONING: o->dtheta_b = cone_dtheta(c, a, b); break;
    case VSR_SCN_TUMBLE: o->dtheta_b = tumble_dtheta(s, a, b); break;
    default: o->dtheta_b = gl5_omega(s, a, b); break;
    }
    o->has_mag = 1;
    o->mag_b = vsr_dq_rotate_inv(o->q_nb, c->mag_n);
    s->q_t = q_t;
    s->t_prev = b;
    s->k++;
    return 1;
}
