/* IMU error model (see imu_model.h). */
#include <math.h>
#include <string.h>
#include "imu_model.h"

void vsr_imu_sensor_init(vsr_imu_sensor *s, const vsr_imu_sensor_cfg *c, uint64_t seed)
{
    memset(s, 0, sizeof *s);
    s->c = *c;
    vsr_rng_seed(&s->rng, seed);
    for (int i = 0; i < 3; i++) {
        s->b[i] = c->bias[i] + (c->bias_sigma > 0.0 ? c->bias_sigma * vsr_rng_normal(&s->rng) : 0.0);
        for (int j = 0; j < 3; j++) s->m[i][j] = (i == j) ? 1.0 : 0.0;
        s->m[i][i] += c->scale[i] + (c->scale_sigma > 0.0 ? c->scale_sigma * vsr_rng_normal(&s->rng) : 0.0);
    }
    if (c->misalign > 0.0)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                if (i != j) s->m[i][j] = c->misalign * vsr_rng_normal(&s->rng);
}

static void apply_m(const vsr_imu_sensor *s, const double x[3], double y[3])
{
    for (int i = 0; i < 3; i++) y[i] = s->m[i][0] * x[0] + s->m[i][1] * x[1] + s->m[i][2] * x[2];
}

static void bias_walk(vsr_imu_sensor *s, double dt)
{
    if (s->c.bias_rw > 0.0)
        for (int i = 0; i < 3; i++) s->b[i] += s->c.bias_rw * sqrt(dt) * vsr_rng_normal(&s->rng);
}

vsr_dvec3 vsr_imu_sensor_rate(vsr_imu_sensor *s, vsr_dvec3 x, double dt, unsigned *clip)
{
    double in[3] = { x.x, x.y, x.z }, y[3];
    *clip = 0;
    bias_walk(s, dt);
    apply_m(s, in, y);
    for (int i = 0; i < 3; i++) {
        y[i] += s->b[i];
        if (s->c.noise > 0.0 && dt > 0.0) y[i] += s->c.noise / sqrt(dt) * vsr_rng_normal(&s->rng);
        if (s->c.lsb > 0.0) y[i] = nearbyint(y[i] / s->c.lsb) * s->c.lsb;
        if (s->c.range > 0.0 && fabs(y[i]) > s->c.range) {
            y[i] = copysign(s->c.range, y[i]);
            *clip |= 1u << i;
        }
    }
    return vsr_dv(y[0], y[1], y[2]);
}

vsr_dvec3 vsr_imu_sensor_incr(vsr_imu_sensor *s, vsr_dvec3 dx, double dt, unsigned *clip)
{
    double in[3] = { dx.x, dx.y, dx.z }, y[3];
    *clip = 0;
    bias_walk(s, dt);
    apply_m(s, in, y);
    for (int i = 0; i < 3; i++) {
        y[i] += s->b[i] * dt;
        if (s->c.noise > 0.0) y[i] += s->c.noise * sqrt(dt) * vsr_rng_normal(&s->rng);
        double lim = s->c.range * dt;
        if (s->c.range > 0.0 && fabs(y[i]) > lim) {
            y[i] = copysign(lim, y[i]);
            *clip |= 1u << i;
        }
        if (s->c.lsb > 0.0) {
            double want = y[i] + s->resid[i];
            double q = nearbyint(want / s->c.lsb) * s->c.lsb;
            if (s->c.range > 0.0 && fabs(q) > lim) q = trunc(want / s->c.lsb) * s->c.lsb;
            s->resid[i] = want - q;
            y[i] = q;
        }
    }
    return vsr_dv(y[0], y[1], y[2]);
}

void vsr_imu_cfg_ideal(vsr_imu_cfg *c)
{
    memset(c, 0, sizeof *c);
}

void vsr_imu_init(vsr_imu *m, const vsr_imu_cfg *c, uint64_t seed)
{
    vsr_imu_sensor_init(&m->gyro, &c->gyro, seed * 3 + 0x67);
    vsr_imu_sensor_init(&m->accel, &c->accel, seed * 3 + 0x61);
    vsr_imu_sensor_init(&m->mag, &c->mag, seed * 3 + 0x6d);
}
