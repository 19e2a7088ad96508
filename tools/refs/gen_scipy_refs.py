#!/usr/bin/env python3
"""Generate tests/ref_scipy.h: reference vectors from scipy's Rotation, an
implementation independent of versor (and of tests/ref.c), for the unit tests
that run on the host and on the Cortex-M4F target.

Every input is a float32 value; scipy computes in float64 on those exact
values; the outputs are stored as float32 (rounded once). Usage:

    .venv/bin/python tools/refs/gen_scipy_refs.py > tests/ref_scipy.h

scipy is scalar-last (x, y, z, w); the header is scalar-first (w, x, y, z).
"""
import sys
import numpy as np
import scipy
from scipy.integrate import quad
from scipy.spatial.transform import Rotation as R, Slerp

N = 200
rng = np.random.default_rng(20261213)


def f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def unit_quats(n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    return f32(q)  # scalar-first w, x, y, z, float32-exact


def sf(q):   # scalar-first -> scipy
    return R.from_quat(q[:, [1, 2, 3, 0]])


def to_sf(r):  # scipy (one rotation or many) -> scalar-first rows, w >= 0
    q = np.atleast_2d(r.as_quat())[:, [3, 0, 1, 2]]
    q[q[:, 0] < 0] *= -1
    return q


def c_float(v):
    s = f"{v:.9g}"
    if "." not in s and "e" not in s and "n" not in s:
        s += ".0"
    return s + "f"


def c_array(name, a, cols):
    a = np.asarray(a, dtype=np.float32).reshape(-1, cols)
    rows = ",\n".join("    { " + ", ".join(c_float(v) for v in row) + " }" for row in a)
    return f"static const float {name}[{len(a)}][{cols}] = {{\n{rows}\n}};\n"


def hamilton(a, b):
    """Hamilton product of scalar-first quaternions (numpy, rows)."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by + ay * bw + az * bx - ax * bz,
                     aw * bz + az * bw + ax * by - ay * bx], axis=-1)


def log_scales(lo, hi, n):
    return 10.0 ** rng.uniform(lo, hi, size=(n, 1))


def raw_sf(r):        # scipy (one rotation or many) -> scalar-first rows, sign as scipy keeps it
    return np.atleast_2d(r.as_quat())[:, [3, 0, 1, 2]]


def algebra(p, q, v, t):
    """The quaternion algebra and vector routines (second table)."""
    n = len(p)
    out = []
    out.append(c_array("scipy_rotinv_pv", sf(p).inv().apply(v), 3))
    out.append(c_array("scipy_ldiv_pq", to_sf(sf(p).inv() * sf(q)), 4))     # vsr_quat_ldiv(p, q) = p^-1 q
    out.append(c_array("scipy_rdiv_pq", to_sf(sf(p) * sf(q).inv()), 4))     # vsr_quat_rdiv(p, q) = p q^-1
    # non-unit quaternions over 36 decades (quotients stay finite in float): the
    # scaled slow paths beyond 2^+-50
    nu = f32(rng.normal(size=(n, 4)) * log_scales(-18, 18, n))
    nu2 = f32(rng.normal(size=(n, 4)) * log_scales(-18, 18, n))
    nn, nn2 = np.linalg.norm(nu, axis=1), np.linalg.norm(nu2, axis=1)
    out.append(c_array("scipy_nu", nu, 4))
    out.append(c_array("scipy_nu2", nu2, 4))
    out.append(c_array("scipy_norm_nu", nn, 1))
    out.append(c_array("scipy_normalize_nu", raw_sf(sf(nu)), 4))
    out.append(c_array("scipy_inv_nu", raw_sf(sf(nu).inv()) / nn[:, None], 4))   # conj(q) / |q|^2
    out.append(c_array("scipy_ldiv_nu", to_sf(sf(nu).inv() * sf(nu2)) * (nn2 / nn)[:, None], 4))
    out.append(c_array("scipy_rdiv_nu", to_sf(sf(nu) * sf(nu2).inv()) * (nn / nn2)[:, None], 4))
    out.append(c_array("scipy_angle_nu", sf(nu).magnitude(), 1))
    out.append(c_array("scipy_angle_between_nu", (sf(nu).inv() * sf(nu2)).magnitude(), 1))
    # axis (any length) and angle in [-2 pi, 2 pi]
    axis = f32(rng.normal(size=(n, 3)) * log_scales(-3, 3, n))
    ang = f32(rng.uniform(-2 * np.pi, 2 * np.pi, size=n))
    out.append(c_array("scipy_axis", axis, 3))
    out.append(c_array("scipy_axis_angle", ang, 1))
    out.append(c_array("scipy_quat_of_axis_angle",
                       to_sf(R.from_rotvec(axis / np.linalg.norm(axis, axis=1)[:, None] * ang[:, None])), 4))
    # two vectors: the first 160 at random, 20 within 1e-4..1e-2 rad of parallel,
    # 20 within 1e-2..1e-1 rad of antiparallel; scipy's single-pair align_vectors
    # is the shortest rotation
    fr = rng.normal(size=(n, 3))
    to = rng.normal(size=(n, 3))
    for i in range(160, n):
        near = rng.normal(size=3)
        near -= fr[i] * np.dot(near, fr[i]) / np.dot(fr[i], fr[i])
        gap = 10.0 ** rng.uniform(-4, -2) if i < 180 else np.pi - 10.0 ** rng.uniform(-2, -1)
        to[i] = R.from_rotvec(near / np.linalg.norm(near) * gap).apply(fr[i])
    fr, to = f32(fr * log_scales(-3, 3, n)), f32(to * log_scales(-3, 3, n))
    tv = np.array([to_sf(R.align_vectors(to[i:i + 1], fr[i:i + 1])[0])[0] for i in range(n)])
    out.append(c_array("scipy_tv_from", fr, 3))
    out.append(c_array("scipy_tv_to", to, 3))
    out.append(c_array("scipy_quat_of_tv", tv, 4))
    # nlerp along the shorter arc (numpy): ((1 - t) p + t q') / |.|, q' = +-q with p.q' >= 0
    sgn = np.where(np.sum(p * q, axis=1) < 0, -1.0, 1.0)[:, None]
    qs = q * sgn
    nl = (1 - t)[:, None] * p + t[:, None] * qs
    out.append(c_array("scipy_nlerp_pq", nl / np.linalg.norm(nl, axis=1)[:, None], 4))
    # the seed's interpolation from p to q' at quaternion angle phi = t phi21
    # (rounded to float): compared with scipy_slerp_pq, Slerp at t
    phi21 = np.arccos(np.clip(np.sum(p * qs, axis=1), -1, 1))
    out.append(c_array("scipy_seed_phi", t * phi21, 1))
    # Q(phi) - 1 over 11 decades of |phi| up to 4 rad: w part -2 sin^2(|phi|/4)
    # (numpy, no cancellation), vector part scipy's
    dirs = rng.normal(size=(n, 3))
    e_in = f32(dirs / np.linalg.norm(dirs, axis=1)[:, None] * 10.0 ** rng.uniform(-10, np.log10(4.0), size=(n, 1)))
    e_ang = np.linalg.norm(e_in, axis=1)
    e_ref = np.column_stack([-2 * np.sin(e_ang / 4) ** 2, R.from_rotvec(e_in).as_quat()[:, :3]])
    out.append(c_array("scipy_expm1_in", e_in, 3))
    out.append(c_array("scipy_expm1", e_ref, 4))
    # time derivative 1/2 p (x) (0, v) (numpy product)
    out.append(c_array("scipy_deriv_pv", 0.5 * hamilton(p, np.column_stack([np.zeros(n), v])), 4))
    # vectors over 74 decades (|v|^2 under- and overflows in float)
    vn = f32(rng.normal(size=(n, 3)) * log_scales(-37, 37, n))
    out.append(c_array("scipy_vn", vn, 3))
    out.append(c_array("scipy_vnorm", np.linalg.norm(vn, axis=1), 1))
    out.append(c_array("scipy_vnormalize", vn / np.linalg.norm(vn, axis=1)[:, None], 3))
    w = f32(rng.normal(size=(n, 3)) * 10.0)
    out.append(c_array("scipy_w", w, 3))
    out.append(c_array("scipy_cross_vw", np.cross(v, w), 3))
    mats = f32(sf(p).as_matrix())
    out.append(c_array("scipy_mat_pp1", mats @ np.roll(mats, -1, axis=0), 9))   # M_i M_(i+1 mod N)
    out.append(c_array("scipy_mat_w", np.einsum("nij,nj->ni", mats, w), 3))
    return out


def c_array_double(name, a, cols):
    a = np.asarray(a, dtype=np.float64).reshape(-1, cols)
    rows = ",\n".join("    { " + ", ".join(f"{v:.17g}" for v in row) + " }" for row in a)
    return f"static const double {name}[{len(a)}][{cols}] = {{\n{rows}\n}};\n"


CONING_N = 1200    # samples, divisible by 2 and 3


def coning():
    """Classical coning (docs/coning.md) with scipy: the gyro increments by
    quadrature of the body rate, the truth by composing scipy Rotations, and
    each vsr_att method's algorithm run in double on the float increments."""
    alpha, f, h, phase = np.radians(5.0), 37.3, 1e-3, 0.3
    om = 2 * np.pi * f
    s, c = np.sin(alpha / 2), np.cos(alpha / 2)
    ax = np.array([1.0, 2.0, 3.0])
    q0 = R.from_rotvec(np.radians(130.0) * ax / np.linalg.norm(ax))

    def truth(time):
        th = om * time + phase
        return q0 * R.from_quat([0.0, s * np.cos(th), s * np.sin(th), c])

    rate = (lambda time: -2 * om * s * s,
            lambda time: -om * np.sin(alpha) * np.sin(om * time + phase),
            lambda time: om * np.sin(alpha) * np.cos(om * time + phase))
    d = np.array([[quad(rate[j], k * h, (k + 1) * h, epsabs=1e-15, epsrel=1e-12)[0] for j in range(3)]
                  for k in range(CONING_N)])
    d = f32(d)
    end = truth(CONING_N * h)
    start32 = f32(raw_sf(truth(0.0)))   # the float q0 given to vsr_att_init
    start = sf(start32)[0]

    def compose(rotvecs):
        r = start
        for a in rotvecs:
            r = r * R.from_rotvec(a)
        return r

    def euler_rv(a):    # q + 1/2 q (x) (0, a), renormalised: 2 atan(|a|/2) about a
        n = np.linalg.norm(a)
        return a * (2 * np.arctan(n / 2) / n)

    def rk4(q, d1, d2):  # one RK4 step over both samples, w(t) T linear: 3 d1 - d2, d1 + d2, 3 d2 - d1
        def f(qq, wt):
            return 0.5 * hamilton(qq[None], np.concatenate([[0.0], wt])[None])[0]
        w0, wm, w1 = 3 * d1 - d2, d1 + d2, 3 * d2 - d1
        k1 = f(q, w0)
        k2 = f(q + k1 / 2, wm)
        k3 = f(q + k2 / 2, wm)
        k4 = f(q + k3, w1)
        q = q + (k1 + 2 * k2 + 2 * k3 + k4) / 6
        return q / np.linalg.norm(q)

    q = raw_sf(start)[0]
    for k in range(0, CONING_N, 2):
        q = rk4(q, d[k], d[k + 1])
    c2 = [d[k] + d[k + 1] + (2.0 / 3.0) * np.cross(d[k], d[k + 1]) for k in range(0, CONING_N, 2)]
    c3 = [d[k] + d[k + 1] + d[k + 2] + (9.0 / 20.0) * np.cross(d[k], d[k + 2])
          + (27.0 / 40.0) * np.cross(d[k + 1], d[k + 2] - d[k]) for k in range(0, CONING_N, 3)]
    ends = [raw_sf(compose([euler_rv(a) for a in d]))[0], raw_sf(compose(d))[0], q,
            raw_sf(compose(c2))[0], raw_sf(compose(c3))[0]]
    vs_truth = [(end.inv() * sf(e[None])).magnitude()[0] for e in ends]
    out = ["\n/* Classical coning: alpha 5 deg, f 37.3 Hz, phase 0.3, q0 130 deg about (1, 2, 3),\n"
           " * %d increments of 1 ms by quadrature; the start truth rounded to float (q0 for\n"
           " * vsr_att_init) and the end truth; each method's\n"
           " * algorithm in double on these float increments (EULER, EXACT, RK4, CONING2,\n"
           " * CONING3) and its angle from the end truth. */\n" % CONING_N]
    out.append("#define SCIPY_CONING_N %d\n" % CONING_N)
    out.append(c_array("scipy_coning_dth", d, 3))
    out.append(c_array("scipy_coning_start", start32, 4))
    out.append(c_array_double("scipy_coning_end", raw_sf(end), 4))
    out.append(c_array_double("scipy_coning_alg", np.array(ends), 4))
    out.append(c_array_double("scipy_coning_alg_vs_truth", np.array(vs_truth), 1))
    return out


def far_mats(n=256):
    """Matrices far from any rotation and their nearest rotation (Frobenius):
    scipy's from_matrix (SVD orthogonalisation) where det > 0, which is all it
    takes; numpy's eigh of Davenport's K where det < 0. The gap is (l1 - l2) /
    (l1 - l4) of K's eigenvalues (an eigenvector's error grows as it shrinks).
    Its own generator, so that the arrays above do not change."""
    g = np.random.default_rng(20261214)
    ms, qs, gaps = [], [], []
    for i in range(n):
        u = g.uniform(-1, 1, (3, 3))
        if i % 4 == 0:
            m = u
        elif i % 4 == 1:
            m = np.triu(u) + np.triu(u, 1).T
        elif i % 4 == 2:
            m = np.diag(3 * np.diag(u) + 1)
        else:
            m = R.from_quat(g.normal(size=4)).as_matrix() + 0.5 * u
        m = f32(m)
        k = np.array([[m[0, 0] + m[1, 1] + m[2, 2], m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]],
                      [m[2, 1] - m[1, 2], m[0, 0] - m[1, 1] - m[2, 2], m[0, 1] + m[1, 0], m[0, 2] + m[2, 0]],
                      [m[0, 2] - m[2, 0], m[0, 1] + m[1, 0], m[1, 1] - m[0, 0] - m[2, 2], m[1, 2] + m[2, 1]],
                      [m[1, 0] - m[0, 1], m[0, 2] + m[2, 0], m[1, 2] + m[2, 1], m[2, 2] - m[0, 0] - m[1, 1]]])
        lam, vec = np.linalg.eigh(k)
        if np.linalg.det(m) > 0:
            q = to_sf(R.from_matrix(m))[0]
        else:
            q = vec[:, -1] * (1 if vec[0, -1] >= 0 else -1)
        ms.append(m.ravel()); qs.append(q); gaps.append((lam[-1] - lam[-2]) / (lam[-1] - lam[0]))
    return [c_array("scipy_far_m", np.array(ms), 9), c_array("scipy_far_q", np.array(qs), 4),
            c_array("scipy_far_gap", np.array(gaps), 1), "#define REF_SCIPY_FAR_N %d\n" % n]


def main():
    out = []
    p, q = unit_quats(N), unit_quats(N)
    v = f32(rng.normal(size=(N, 3)) * 10.0)
    t = f32(rng.uniform(0, 1, size=N))
    # composition: (P * Q).apply(x) == P.apply(Q.apply(x)), the Hamilton product p q
    pq = to_sf(sf(p) * sf(q))
    rot_v = sf(p).apply(v)
    mats = sf(p).as_matrix()
    mats32 = f32(mats)
    from_m = to_sf(R.from_matrix(mats32))
    rv = f32(sf(q).as_rotvec() * rng.uniform(0.0, 1.0, size=(N, 1)) ** 3)   # spread of sizes
    from_rv = to_sf(R.from_rotvec(rv))
    to_rv = sf(p).as_rotvec()
    ypr = sf(p).as_euler("ZYX")       # intrinsic z-y'-x'': yaw, pitch, roll
    eul = f32(np.column_stack([rng.uniform(-np.pi, np.pi, N), rng.uniform(-1.5, 1.5, N), rng.uniform(-np.pi, np.pi, N)]))
    from_e = to_sf(R.from_euler("ZYX", eul[:, [2, 1, 0]]))   # columns stored roll, pitch, yaw
    sl = np.array([to_sf(Slerp([0.0, 1.0], R.from_quat(np.stack([p[i], q[i]])[:, [1, 2, 3, 0]]))([t[i]]))[0]
                   for i in range(N)])
    out.append("/* Generated by tools/refs/gen_scipy_refs.py with scipy %s, numpy %s: do not edit.\n"
               " * Reference values from scipy.spatial.transform.Rotation, an independent\n"
               " * implementation; quaternions scalar first (w, x, y, z), w >= 0 where scipy's\n"
               " * result is a rotation (compare up to sign). */\n" % (scipy.__version__, np.__version__))
    out.append("#ifndef REF_SCIPY_H\n#define REF_SCIPY_H\n\n#define REF_SCIPY_N %d\n\n" % N)
    out.append(c_array("scipy_p", p, 4))
    out.append(c_array("scipy_q", q, 4))
    out.append(c_array("scipy_v", v, 3))
    out.append(c_array("scipy_t", t, 1))
    out.append(c_array("scipy_pq", pq, 4))
    out.append(c_array("scipy_rot_pv", rot_v, 3))
    out.append(c_array("scipy_mat_p", mats, 9))
    out.append(c_array("scipy_quat_of_mat_p", from_m, 4))
    out.append(c_array("scipy_rotvec_in", rv, 3))
    out.append(c_array("scipy_quat_of_rotvec", from_rv, 4))
    out.append(c_array("scipy_rotvec_of_p", to_rv, 3))
    out.append(c_array("scipy_euler_of_p", ypr[:, [2, 1, 0]], 3))   # roll, pitch, yaw
    out.append(c_array("scipy_euler_in", eul, 3))
    out.append(c_array("scipy_quat_of_euler", from_e, 4))
    out.append(c_array("scipy_slerp_pq", sl, 4))
    out.extend(algebra(p, q, v, t))
    out.extend(coning())
    out.extend(far_mats())
    out.append("\n#endif\n")
    sys.stdout.write("".join(out))


if __name__ == "__main__":
    main()
