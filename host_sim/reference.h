/* Double-precision reference of the node's attitude algorithm, for the
 * end-to-end accuracy bound: the library's vsr_att (att.h) is documented to
 * stay within ~1e-7 rad of "the algorithm's own (double-precision) result";
 * this is that result, for exactly the input the node receives (the sim's own
 * frames decoded with the library's decoder) or for the ideal, unquantised
 * input (to separate quantisation from algorithm error).
 *
 * Algorithm (att.h, VSR_ATT_CONING2): two-sample coning-compensated rotation
 * vectors phi = d1 + d2 + (2/3) d1 x d2, q <- q (x) Q(phi). CAN FD: the
 * increments are the delta-angles. Classic CAN (rates): increments from
 * VSR_ATT_RECON_CUBIC, the integral of the cubic through four rate samples,
 * final one sample late; the first interval (no sample at its start) is the
 * quadratic through the first three samples extrapolated back; q after the newest sample is the committed q
 * propagated over the open increments and the provisional newest interval
 * (quadratic through the last three samples). Start as the node (node.h):
 * q at the first sample, which is not integrated; feed samples 1, 2, ... */
#ifndef VERSOR_HOST_REFERENCE_H
#define VERSOR_HOST_REFERENCE_H

#include <stddef.h>
#include "dmath.h"
#include "versor/can_imu.h"

typedef struct {
    int fd;                   /* 1: delta-angle input, 0: rate input */
    vsr_dquat q;              /* committed */
    vsr_dvec3 dth0;           /* open first increment of a CONING2 pair */
    int n_dth;
    vsr_dvec3 w[4];           /* rate history, newest last */
    double dt[3];             /* spacings, newest last */
    int n_rate;
    vsr_dvec3 phi_pend;       /* open part for get() */
    int pend;
    unsigned long long samples, undecodable;
} vsr_ref;

void vsr_ref_init(vsr_ref *r, vsr_dquat q_init, int fd);
/* One sample as encoded: decodes the frames (library decoder) and adds the
 * gyro (classic) or delta-angle (FD) values that the node will see. dt is the
 * wire time step (s). */
void vsr_ref_add_wire(vsr_ref *r, const vsr_can_ids *ids, const vsr_can_frame *f, size_t n, double dt);
/* The ideal sample: rate omega_b at the sample instant (classic) or the exact increment (FD). */
void vsr_ref_add_ideal(vsr_ref *r, vsr_dvec3 omega_b, vsr_dvec3 dtheta_b, double dt);
/* q_nb after the samples so far. */
vsr_dquat vsr_ref_get(const vsr_ref *r);
const char *vsr_ref_method_name(const vsr_ref *r);

#endif
