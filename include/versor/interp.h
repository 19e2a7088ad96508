/* Interpolation between rotations (seed 4.5). */
#ifndef VERSOR_INTERP_H
#define VERSOR_INTERP_H

#include "quat.h"

/* Spherical linear interpolation from a (t = 0) to b (t = 1) along the
 * shorter arc (b is negated when a.b < 0), constant angular rate in t.
 * Unit result for any finite inputs (they are normalised); t outside [0, 1]
 * extrapolates at the same rate (error about (1 + |t|) eps: the inputs'
 * rounding is carried |t| times; a t whose angle t th overflows, |t| near
 * FLT_MAX, gives the identity). Nearly equal inputs use a series,
 * antipodal ones (b = -a) give a. Non-finite input -> identity. */
vsr_quat vsr_quat_slerp(vsr_quat a, vsr_quat b, float t);

/* Normalised linear interpolation along the shorter arc: cheaper than slerp,
 * same end points, non-constant rate; t outside [0, 1] takes the same
 * formula (1 - t) a + t b. The arc is the shorter one at any scale of a and
 * b (a tiny or huge a.b is decided on the normalised inputs). Unit result;
 * degenerate (a zero or non-finite combination, e.g. from FLT_MAX inputs)
 * -> a normalised. */
vsr_quat vsr_quat_nlerp(vsr_quat a, vsr_quat b, float t);

/* The seed's 4.5 construction for unit U10, U20 (0-frame to 1- and 2-frames):
 * with U21 = conj(U10) U20 = cos(phi21) + u21 sin(phi21), returns U_x0 = U10 (cos(phi) + u21 sin(phi)),
 * the point at quaternion angle `phi` (half the rotation angle, 0..phi21)
 * along the great circle from U10 to U20; phi is clamped to [0, phi21] (a
 * non-finite phi gives U10). No shortest-arc flip (the seed's
 * form); vsr_quat_slerp is the usual shortest-path interface. Near U20 = -U10
 * the great circle itself is ill-conditioned (its direction is the vector
 * part of U21, which then cancels): within 1e-7 of it the point can be far
 * from the exact one for the float inputs; U20 = -U10 exactly gives U10. */
vsr_quat vsr_quat_interp_seed(vsr_quat u10, vsr_quat u20, float phi);

#endif
