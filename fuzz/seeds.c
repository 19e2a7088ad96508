/* Writes the seed corpus fuzz/corpus/<harness>/ (make fuzz-seeds): a few
 * meaningful inputs per harness in the harness's own input format, so that
 * fuzzing starts from valid rotations, realistic integrator streams and
 * correctly encoded CAN traffic (with valid CRCs, from the library's own
 * encoders) as well as the classic corner values. Deterministic. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "versor/versor.h"

/* ---- a growable output buffer ------------------------------------------------ */

typedef struct { unsigned char b[65536]; size_t n; } buf;
static void put8(buf *o, unsigned v) { if (o->n < sizeof o->b) o->b[o->n++] = (unsigned char)v; }
static void put16(buf *o, unsigned v) { put8(o, v & 0xFFu); put8(o, (v >> 8) & 0xFFu); }
static void put32(buf *o, uint32_t v) { put16(o, v & 0xFFFFu); put16(o, v >> 16); }
static void put64(buf *o, uint64_t v) { put32(o, (uint32_t)v); put32(o, (uint32_t)(v >> 32)); }
static void putf(buf *o, float f) { uint32_t u; memcpy(&u, &f, 4); put32(o, u); }
static void putq(buf *o, vsr_quat q) { putf(o, q.w); putf(o, q.x); putf(o, q.y); putf(o, q.z); }
static void putv(buf *o, vsr_vec3 v) { putf(o, v.x); putf(o, v.y); putf(o, v.z); }

static const char *g_root;
static void mkdir_p(const char *d) { if (mkdir(d, 0755) != 0 && errno != EEXIST) { perror(d); exit(1); } }
static void save(const char *harness, const char *name, const buf *o)
{
    char dir[512], path[600];
    snprintf(dir, sizeof dir, "%s/%s", g_root, harness);
    mkdir_p(dir);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(o->b, 1, o->n, f) != o->n || fclose(f) != 0) { perror(path); exit(1); }
}

static float bits(uint32_t u) { float f; memcpy(&f, &u, 4); return f; }
static vsr_quat qm(float w, float x, float y, float z) { return vsr_quat_make(w, x, y, z); }
static vsr_vec3 vm(float x, float y, float z) { return vsr_vec3_make(x, y, z); }

/* ---- numeric: p, q (4 floats each), v, w (3), s, t, M (9) -------------------- */

static void numeric_one(const char *name, vsr_quat p, vsr_quat q, vsr_vec3 v, vsr_vec3 w, float s, float t, const float *m9)
{
    buf o = { .n = 0 };
    putq(&o, p); putq(&o, q); putv(&o, v); putv(&o, w); putf(&o, s); putf(&o, t);
    for (int i = 0; i < 9; i++) putf(&o, m9 ? m9[i] : (i % 4 == 0 ? 1.0f : 0.0f));
    save("numeric", name, &o);
}

static void seeds_numeric(void)
{
    const float nan = bits(0x7FC00001u), inf = bits(0x7F800000u), sub = bits(0x00000003u), huge = 3.0e38f;
    vsr_quat r1 = vsr_quat_from_axis_angle(vm(1.0f, 2.0f, 3.0f), 1.0f);
    vsr_quat near_pi = vsr_quat_from_axis_angle(vm(0.0f, 1.0f, 1.0f), 3.1415f);
    vsr_quat lock = vsr_quat_from_euler((vsr_euler){ 0.1f, 1.5707964f, 0.3f });
    vsr_mat3 m = vsr_quat_to_mat3(r1);
    float m9[9], skew[9];
    for (int i = 0; i < 9; i++) { m9[i] = m.m[i / 3][i % 3]; skew[i] = m9[i] * (i == 4 ? 1.01f : 1.0f) + (i == 1 ? 0.02f : 0.0f); }
    numeric_one("zeros", qm(0, 0, 0, 0), qm(0, 0, 0, 0), vm(0, 0, 0), vm(0, 0, 0), 0.0f, 0.0f, NULL);
    numeric_one("identity", vsr_quat_identity(), vsr_quat_identity(), vm(1e-3f, 0, 0), vm(0, 0, 1), 0.5f, 0.5f, NULL);
    numeric_one("rotations", r1, near_pi, vm(0.3f, -0.2f, 0.1f), vm(-0.3f, 0.2f, -0.1f), 2.0f, 0.25f, m9);
    numeric_one("near_pi", near_pi, vsr_quat_scale(near_pi, -1.0f), vm(3.14159f, 0, 0), vm(0, 1, 0), 3.14159265f, 1.0f, m9);
    numeric_one("gimbal_lock", lock, r1, vm(0.1f, 1.5707964f, 0.3f), vm(0.0f, 0.0f, -1.0f), -1.0f, 0.75f, skew);
    numeric_one("small", qm(1.0f, 1e-6f, -2e-7f, 3e-8f), qm(1.0f, 1.1e-6f, -2e-7f, 3e-8f), vm(1e-20f, 1e-30f, 0),
                vm(1e-20f, -1e-30f, 0), 1e-7f, 1e-4f, m9);
    numeric_one("antiparallel", r1, vsr_quat_scale(r1, -1.0f), vm(1, 2, 3), vm(-1, -2, -3), 0.0f, 0.5f, m9);
    numeric_one("nan", qm(nan, 0, 0, 1), qm(1, nan, 0, 0), vm(nan, 0, 0), vm(0, 0, nan), nan, nan, NULL);
    numeric_one("inf", qm(inf, 0, 0, 0), qm(1, 0, -inf, 0), vm(inf, 1, 0), vm(0, -inf, 0), inf, -inf, NULL);
    numeric_one("subnormal", qm(sub, sub, 0, 0), qm(0, 0, sub, sub), vm(sub, 0, sub), vm(0, sub, 0), sub, sub, NULL);
    numeric_one("huge", qm(huge, huge, -huge, 1), qm(1, 0, 0, huge), vm(huge, huge, 0), vm(1e30f, 0, 0), huge, 1e30f, NULL);
    numeric_one("neg_zero", qm(-0.0f, -0.0f, 0, -0.0f), qm(-1.0f, -0.0f, 0, 0), vm(-0.0f, 0, 0), vm(0, -0.0f, 0), -0.0f, -0.0f, NULL);
    numeric_one("extrapolate", r1, near_pi, vm(100.0f, -50.0f, 25.0f), vm(1, 1, 1), 1e4f, 3.0f, skew);
    /* F11: 1e-2 R to from_mat3 (the scale of the harness's s to_mat3(q) is |m00|) */
    float scaled[9];
    for (int i = 0; i < 9; i++) scaled[i] = 1e-2f * m9[i];
    numeric_one("regress_f11_scaled_rotation", r1, near_pi, vm(0.3f, -0.2f, 0.1f), vm(-0.3f, 0.2f, -0.1f), 2.0f, 0.25f, scaled);
    /* F12: 7/6 J - 1/2 I, whose Shepperd w column is an eigenvector of K + I but not the largest one */
    const float h = 7.0f / 6.0f, d = 2.0f / 3.0f, far[9] = { d, h, h, h, d, h, h, h, d };
    numeric_one("regress_f12_far_matrix", r1, near_pi, vm(0.3f, -0.2f, 0.1f), vm(-0.3f, 0.2f, -0.1f), 2.0f, 0.25f, far);
}

/* ---- att: q0, method, recon, then ops (fuzz_att.c) ---------------------------- */

static void att_head(buf *o, vsr_quat q0, unsigned method, unsigned recon) { putq(o, q0); put8(o, method); put8(o, recon); }
/* A quantised dtheta op (int16 * 2e-4 rad) or rate op (int16 * 1e-3 rad/s, dt u16 * 1e-5 s). */
static void att_dtheta(buf *o, float x, float y, float z)
{ put8(o, 0); put16(o, (unsigned)(int16_t)lrintf(x / 2e-4f)); put16(o, (unsigned)(int16_t)lrintf(y / 2e-4f)); put16(o, (unsigned)(int16_t)lrintf(z / 2e-4f)); }
static void att_rate(buf *o, float x, float y, float z, float dt)
{ put8(o, 2); put16(o, (unsigned)(int16_t)lrintf(x / 1e-3f)); put16(o, (unsigned)(int16_t)lrintf(y / 1e-3f)); put16(o, (unsigned)(int16_t)lrintf(z / 1e-3f)); put16(o, (unsigned)lrintf(dt / 1e-5f)); }
static void att_raw(buf *o, unsigned kind, vsr_vec3 v, float dt) { put8(o, 0x80u | kind); putv(o, v); if (kind) putf(o, dt); }

static void seeds_att(void)
{
    char name[64];
    for (unsigned method = 0; method < 5; method++) {
        /* Coning: dtheta of a 1 Hz, 0.1 rad cone at 100 Hz. */
        buf o = { .n = 0 };
        att_head(&o, vsr_quat_identity(), method, 0);
        for (int k = 0; k < 60; k++) {
            float t = (float)k * 0.01f, w = 6.2831853f;
            att_dtheta(&o, 0.0f, 0.1f * (cosf(w * (t + 0.01f)) - cosf(w * t)), 0.1f * (sinf(w * (t + 0.01f)) - sinf(w * t)));
        }
        att_dtheta(&o, 0.0f, 0.0f, 0.0f);
        snprintf(name, sizeof name, "coning_m%u", method);
        save("att", name, &o);
        /* Rates with jitter and a bridged gap, both reconstructions. */
        for (unsigned recon = 0; recon < 2; recon++) {
            o.n = 0;
            att_head(&o, vsr_quat_from_axis_angle(vm(0, 0, 1), 0.5f), method, recon);
            for (int k = 0; k < 40; k++) att_rate(&o, 1.0f, -0.5f + 0.02f * (float)k, 2.0f, k == 20 ? 4e-3f : (k % 2 ? 9e-4f : 1.1e-3f));
            put8(&o, 3);
            snprintf(name, sizeof name, "rate_m%u_r%u", method, recon);
            save("att", name, &o);
        }
    }
    /* Garbage among valid samples: NaN, Inf, negative/zero/huge dt, too-large steps, mixed inputs. */
    buf o = { .n = 0 };
    att_head(&o, qm(0.0f, 0.0f, 0.0f, 0.0f), 3, 0);
    att_dtheta(&o, 1e-3f, 0, 0);
    att_raw(&o, 0, vm(bits(0x7FC00000u), 0, 0), 0);
    att_raw(&o, 2, vm(1, 0, 0), -1e-3f);
    att_raw(&o, 2, vm(1, 0, 0), 0.0f);
    att_raw(&o, 2, vm(1, 0, 0), 3e38f);
    att_raw(&o, 2, vm(1e30f, 0, 0), 1e-31f);
    att_raw(&o, 1, vm(3.2f, 0, 0), 1e-3f);
    att_raw(&o, 0, vm(bits(0x7F800000u), 0, 0), 0);
    att_rate(&o, 0.1f, 0.2f, 0.3f, 1e-3f);
    att_dtheta(&o, 1e-3f, 2e-3f, 0);
    att_raw(&o, 1, vm(1e-3f, 0, 0), bits(0x00000001u));
    att_rate(&o, 0.1f, 0.2f, 0.3f, 1e-3f);
    save("att", "garbage", &o);
    o.n = 0;
    att_head(&o, qm(bits(0x7FC00000u), 1, 0, 0), 9, 7);   /* NaN q0, unknown method and recon */
    for (int k = 0; k < 8; k++) att_raw(&o, 0, vm(3.1f, -0.01f, 0.02f), 0);
    save("att", "big_steps", &o);
}

/* ---- frame programs (fuzz/frames.h) for can and node ------------------------- */

/* One coherent sample: op 2, ctl, three int16 gyro values (wire units). */
static void fp_sample(buf *o, unsigned ctl, int gx, int gy, int gz)
{
    put8(o, 2); put8(o, ctl);
    if (ctl & 0x01u) put8(o, 0);          /* jitter 0 */
    if (ctl & 0x04u) put8(o, 0);          /* flags */
    if (ctl & 0x08u) put8(o, 7);          /* valid */
    put16(o, (unsigned)(int16_t)gx); put16(o, (unsigned)(int16_t)gy); put16(o, (unsigned)(int16_t)gz);
    if (ctl & 0x20u) put8(o, 5);          /* frame order */
    if (ctl & 0x40u) put8(o, 1);          /* frame dropped */
    if (ctl & 0x80u) put8(o, 0x23);       /* foreign id 0x123 between */
}
static void fp_stream(buf *o, int n, unsigned ctl)
{
    for (int k = 0; k < n; k++) fp_sample(o, ctl, 900 + k, -1200, 300 - k);
}
/* Every kind of hostile operation once, between stretches of the stream. */
static void fp_hostile(buf *o)
{
    put8(o, 0x00); put32(o, 0x123u); put8(o, 0); put8(o, 8); for (int i = 0; i < 8; i++) put8(o, (unsigned)i);   /* foreign */
    fp_stream(o, 3, 0);
    put8(o, 0x00); put32(o, 0x081u); put8(o, 0); put8(o, 5); for (int i = 0; i < 5; i++) put8(o, 0xAAu);   /* short on an IMU id */
    put8(o, 0x08); put8(o, 1);                        /* duplicate */
    put8(o, 0x09); put8(o, 2); put8(o, 7);            /* stale counter, re-sealed */
    put8(o, 0x0A); put8(o, 0); put8(o, 7);            /* wrong length */
    put8(o, 0x0B); put8(o, 1); put8(o, 0x13);         /* bit flip: bad CRC */
    put8(o, 0x0C); put8(o, 0); put8(o, 1);            /* as an error frame */
    put8(o, 0x0C); put8(o, 0); put8(o, 0);            /* FD flag flipped: other encoding */
    put8(o, 0x0C); put8(o, 0); put8(o, 2);            /* remote request */
    put8(o, 0x0C); put8(o, 0); put8(o, 3);            /* extended id */
    fp_stream(o, 3, 0x20);                            /* reordered */
    fp_stream(o, 2, 0x40);                            /* incomplete */
    fp_stream(o, 3, 0x80);                            /* interleaved foreign traffic, burst */
    put8(o, 0x0F); put8(o, 40);                       /* burst of 40 copies */
    put8(o, 0x0D); put16(o, 30000);                   /* host clock +30 ms, poll */
    put8(o, 0x2D); put16(o, 500);                     /* host clock backwards */
    fp_stream(o, 3, 0);
    put8(o, 0x2E); put32(o, 3);                       /* 3 samples lost */
    fp_stream(o, 3, 0);
    put8(o, 0x0E); put32(o, 250000);                  /* sensor time jump ahead */
    fp_stream(o, 3, 0);
    put8(o, 0x1E); put32(o, 40000);                   /* sensor time backwards */
    fp_stream(o, 8, 0);
    put8(o, 0x07); put8(o, 0);                        /* raw floats: NaN / Inf */
    for (int i = 0; i < 9; i++) putf(o, i % 3 == 0 ? bits(0x7FC00000u) : (i % 3 == 1 ? bits(0x7F800000u) : 1e30f));
    put8(o, 0x01); put32(o, 0x080u); put8(o, 0); put8(o, 8); for (int i = 0; i < 8; i++) put8(o, 0x55u);   /* forged TIME */
    fp_stream(o, 5, 0);
}

static void seeds_can(void)
{
    for (unsigned kind = 0; kind < 2; kind++) {
        for (unsigned variant = 0; variant < 3; variant++) {
            buf o = { .n = 0 };
            put8(&o, kind); put8(&o, variant == 2 ? 1u : 0u);
            /* encoder check values: accel, mag, gyro x y z, counter, seq, time */
            putf(&o, 9.80665f); putf(&o, 48.0f); putf(&o, 0.5f); putf(&o, -36.0f); putf(&o, bits(0x7FC00000u));
            put8(&o, 14); put32(&o, 65535u); put64(&o, 0xFFFFFFF0ull);
            if (variant == 0) fp_stream(&o, 120, 0);
            else { fp_stream(&o, 20, 0); fp_hostile(&o); fp_stream(&o, 40, 0x01); }
            char name[64];
            snprintf(name, sizeof name, "%s_%s", kind ? "fd" : "classic", variant == 0 ? "stream" : variant == 1 ? "hostile" : "hostile_wrap");
            save("can", name, &o);
        }
    }
}

static void seeds_node(void)
{
    for (unsigned kind = 0; kind < 2; kind++) {
        for (unsigned method = 0; method < 5; method++) {
            buf o = { .n = 0 };
            put8(&o, kind | (method << 1) | (method == 3 ? 0x20u : 0u)); put8(&o, method & 1u);
            fp_stream(&o, 30, 0);
            if (method >= 2) fp_hostile(&o);
            fp_stream(&o, 30, 0x01);
            char name[64];
            snprintf(name, sizeof name, "%s_m%u%s", kind ? "fd" : "classic", method, method >= 2 ? "_hostile" : "");
            save("node", name, &o);
        }
    }
}

int main(int argc, char **argv)
{
    g_root = argc > 1 ? argv[1] : "fuzz/corpus";
    mkdir_p(g_root);
    seeds_numeric();
    seeds_att();
    seeds_can();
    seeds_node();
    return 0;
}
