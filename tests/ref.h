/* Double-precision reference implementations for the tests: written from the
 * seed's formulas independently of src/, in the most direct form, so that a
 * float result can be measured against them. */
#ifndef REF_H
#define REF_H

#include "versor/versor.h"

typedef struct { double w, x, y, z; } rq;
typedef struct { double x, y, z; } rv;
typedef struct { double m[3][3]; } rm;

#define EPS ((double)FLT_EPSILON)

rq   rq_of(vsr_quat q);
rm   rm_of(vsr_mat3 m);
rv   rv_of(vsr_vec3 v);
vsr_quat rq_to_f(rq q);
vsr_vec3 rv_to_f(rv v);
rq   rq_mul(rq p, rq q);                  /* seed 2.2 written out */
rq   rq_conj(rq q);
double rq_norm(rq q);
rq   rq_scale(rq q, double s);
rq   rq_normalize(rq q);
rv   rq_rotate(rq u, rv v);               /* u v conj(u) as two full products */
rm   rq_to_mat(rq u);                     /* columns = rotated basis vectors */
rq   rm_to_quat(rm m);                    /* via the eigen-free Shepperd in double */
rm   rm_nearest_rotation(rm m);           /* polar factor by Newton iteration */
double rm_det(rm m);
rq   rm_nearest_quat(rm m, double *gap);  /* nearest rotation of any M (Davenport's K by Jacobi), w >= 0;
                                             gap: (l1 - l2) / (l1 - l4) of K's eigenvalues l1 >= .. >= l4 */
rq   rv_to_quat(rv a);                    /* seed Q(a) */
rv   rq_to_rotvec(rq u);                  /* seed Q^-1(u), |a| <= pi */
rq   re_to_quat(double roll, double pitch, double yaw);   /* Rz Ry Rx as products */
rq   rq_slerp(rq a, rq b, double t);
double rq_angle_between(rq a, rq b);      /* angle of conj(a) b */
double rv_norm(rv v);

/* Float-side helpers for drawing inputs. */
vsr_quat draw_unit_quat(vt_rng *r);
vsr_quat draw_quat(vt_rng *r, double scale);   /* components uniform in [-scale, scale] */
vsr_vec3 draw_vec3(vt_rng *r, double scale);
vsr_vec3 draw_unit_vec3(vt_rng *r);

/* max over components of |q - ref| with the sign of ref chosen to match. */
double rq_dist_sign(vsr_quat q, rq ref);
/* max over components of |a - b|. */
double rv_dist(vsr_vec3 a, rv b);
/* *w = e when e is larger, or NaN (a NaN error is the worst). */
void ref_worst(double *w, double e);

#endif
