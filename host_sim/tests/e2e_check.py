#!/usr/bin/env python3
"""Judges the end-to-end runs of host_sim/tests/e2e.sh: exact fault-counter
agreement between simulator and node, accuracy against truth within the
algorithm's own (double-precision) result for the input given, throughput;
on the recorded cases, the node's last VERSOR_HEALTH against its exit report.
usage: e2e_check.py OUTDIR   (exit status 1 on any failed check)"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import versor_lcm as vl  # noqa: E402  (the LCM types and the health checks)

out = sys.argv[1]
failures = []
lines = []
recorded = []   # the cases whose LCM recording was checked


def load(path):
    d = {}
    with open(path) as f:
        for ln in f:
            ln = ln.strip()
            if "=" in ln and not ln.startswith("att "):
                k, v = ln.split("=", 1)
                d[k] = v
    return d


def num(d, k):
    return float(d[k])


def quat(d, k):
    return [float(x) for x in d[k].split(",")]


def angle(a, b):
    """Rotation angle of a^-1 b (docs/coning.md: e = q_true* q_est)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    ew = aw * bw + ax * bx + ay * by + az * bz
    ex = aw * bx - ax * bw - ay * bz + az * by
    ey = aw * by - ay * bw - az * bx + ax * bz
    ez = aw * bz - az * bw - ax * by + ay * bx
    return 2.0 * math.atan2(math.sqrt(ex * ex + ey * ey + ez * ez), abs(ew))


def check(case, what, ok, detail=""):
    if not ok:
        failures.append(f"{case}: {what} {detail}")
    return ok


def case_files(name):
    s, n = os.path.join(out, name + ".sim"), os.path.join(out, name + ".node")
    if not (os.path.exists(s) and os.path.exists(n)):
        failures.append(f"{name}: missing output")
        return None, None
    return load(s), load(n)


def common(name, s, n, period_changes=0):
    """Transport and accounting identities every run must satisfy (and the
    period learned once: the sensor's rate is steady unless the case says)."""
    eq = lambda what, a, b: check(name, what, a == b, f"({a} != {b})")
    eq("sim exit status", s.get("sim.rc"), "0")
    eq("node exit status", n.get("node.rc"), "0")
    eq("send failures", int(s["sim.send_failed"]), 0)
    eq("kernel drops (SO_RXQ_OVFL)", int(n["node.kernel_drops"]), 0)
    eq("frames read = frames sent", int(n["node.socket_frames"]), int(s["sim.frames_sent"]))
    eq("assembler saw every frame", int(n["node.frames_rx"]), int(n["node.socket_frames"]))
    eq("frames_rx = used + rejected + pending", int(n["node.frames_rx"]),
       int(n["node.frames_used"]) + int(n["node.frames_rejected"]) + int(n["node.frames_pending"]))
    eq("nothing left pending", int(n["node.frames_pending"]), 0)
    # frames the IMU produced = received and used + rejected (minus the injected
    # extra copies and foreign frames) + lost on purpose (dropped samples)
    produced = int(s["sim.frames_encoded"])
    eq("frames sent = received + rejected + lost", produced,
       int(n["node.frames_used"]) + int(n["node.frames_rejected"]) - int(s["fault.dup_frames"])
       - int(s["fault.burst_frames"]) + int(s["fault.drop_frames"]))
    for k in ("node.bad_len", "node.wrong_format", "node.bad_counter", "node.err_frames", "node.rtr_frames",
              "node.numeric_faults", "node.att_rejected", "node.queue_overruns", "node.output_overruns",
              "node.read_errors", "node.samples_invalid"):
        eq(k, int(n[k]), 0)
    eq("node.period_changes", int(n["node.period_changes"]), period_changes)


def faults(name, s, n):
    classic = s["sim.bus"] == "classic"
    samples = int(s["sim.samples"])
    lost = int(s["fault.drop_samples"]) + int(s["fault.corrupt_broken"]) + int(s["fault.reorder_across"])
    eq = lambda what, a, b: check(name, what, a == b, f"(node {a} != injected {b})")
    eq("bad CRC = corrupted frames", int(n["node.bad_crc"]), int(s["fault.corrupt_frames"]))
    eq("duplicates = duplicated frames", int(n["node.duplicates"]), int(s["fault.dup_frames"]))
    eq("unknown id = burst frames", int(n["node.unknown_id"]), int(s["fault.burst_frames"]))
    eq("samples lost = dropped + broken + overtaken", int(n["node.samples_lost"]), lost)
    eq("time backwards = FD reorders", int(n["node.time_backwards"]), int(s["fault.reorder_across"]))
    eq("incomplete samples = broken classic samples", int(n["node.incomplete_samples"]),
       int(s["fault.corrupt_broken"]) if classic else 0)
    eq("samples ok = sent - lost", int(n["node.samples_ok"]), samples - lost)
    eq("records = samples ok", int(n["node.records"]), int(n["node.samples_ok"]))
    eq("last seq", n.get("node.last_seq"), s.get("truth.last_seq"))
    injected = int(s["fault.total"])
    lines.append(f"{name:24s} injected drop={s['fault.drop_samples']} corrupt={s['fault.corrupt_frames']}"
                 f"(broken {s['fault.corrupt_broken']}) dup={s['fault.dup_frames']} reorder={s['fault.reorder_within']}"
                 f"/{s['fault.reorder_across']} burst={s['fault.burst_frames']} | node crc={n['node.bad_crc']}"
                 f" dup={n['node.duplicates']} unknown={n['node.unknown_id']} lost={n['node.samples_lost']}"
                 f" backwards={n['node.time_backwards']} incomplete={n['node.incomplete_samples']}"
                 f" | frames {s['sim.frames_sent']} sent = {n['node.frames_used']} used + {n['node.frames_rejected']} rejected")
    check(name, "some fault was injected", injected > 0)


def errvec(q_true, q_est):
    """Rotation vector e with q_est = q_true Q(e) (body-frame error)."""
    aw, ax, ay, az = q_true[0], -q_true[1], -q_true[2], -q_true[3]
    bw, bx, by, bz = q_est
    ew = aw * bw - ax * bx - ay * by - az * bz
    ex = aw * bx + ax * bw + ay * bz - az * by
    ey = aw * by + ay * bw + az * bx - ax * bz
    ez = aw * bz + az * bw + ax * by - ay * bx
    if ew < 0:
        ew, ex, ey, ez = -ew, -ex, -ey, -ez
    vn = math.sqrt(ex * ex + ey * ey + ez * ez)
    if vn == 0:
        return [0.0, 0.0, 0.0]
    k = 2.0 * math.atan2(vn, ew) / vn
    return [ex * k, ey * k, ez * k]


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def vec(d, k):
    return [float(x) for x in d[k].split(",")]


def delivered(name, s, n):
    """Every sample the simulator sent was used, none lost, the last one last."""
    eq = lambda what, a, b: check(name, what, a == b, f"({a} != {b})")
    eq("every sample received and used", int(n["node.samples_ok"]), int(s["sim.samples"]))
    eq("no sample lost", int(n["node.samples_lost"]), 0)
    eq("last seq", n["node.last_seq"], s["truth.last_seq"])


def live_offline(name, s, q_node):
    """The live node's last attitude against the library fed the same frames offline; the angle."""
    off = angle(quat(s, "ref.q_offline_node_last"), q_node)
    check(name, "live node = library on the same frames offline", off <= 1e-6, f"({off:.3g} rad)")
    return off


def accuracy(name, s, n, classic):
    """The node's error against truth must be what the library makes of this
    input: (1) the live node equals the library fed the same frames offline;
    (2) its error vector equals the library's error on unquantised input plus
    the quantisation effect measured by the double-precision reference of the
    algorithm (reference.h) on wire vs unquantised input. FD: also within the
    float implementation bound of the algorithm's own double result."""
    samples = int(s["sim.samples"])
    eq = lambda what, a, b: check(name, what, a == b, f"({a} != {b})")
    delivered(name, s, n)
    eq("records", int(n["node.records"]), samples)
    eq("no frame rejected", int(n["node.frames_rejected"]), 0)
    q_true, q_node = quat(s, "truth.q_last"), quat(n, "node.q_last")
    e_node = errvec(q_true, q_node)
    err = norm(e_node)
    e_w, e_i, e_l = vec(s, "ref.e_wire"), vec(s, "ref.e_ideal"), vec(s, "ref.e_lib_ideal")
    pred = [l + w - i for l, w, i in zip(e_l, e_w, e_i)]
    miss = norm([a - b for a, b in zip(e_node, pred)])
    quant = norm([w - i for w, i in zip(e_w, e_i)])
    off = live_offline(name, s, q_node)
    check(name, "error = library's on unquantised input + quantisation effect", miss <= 1e-6,
          f"(|e_node - prediction| = {miss:.3g} rad)")
    if not classic:
        impl = norm([a - b for a, b in zip(e_node, e_w)])
        check(name, "within 5e-7 rad of the algorithm's double result on this input", impl <= 5e-7, f"({impl:.3g})")
    lines.append(f"{name:24s} {samples} samples: error vs truth {err:.3g} rad ({math.degrees(err) * 3600:.3g} arcsec);"
                 f" library on unquantised input {norm(e_l):.3g}; quantisation effect (double ref) {quant:.3g};"
                 f" prediction missed by {miss:.2g}; live = offline node to {off:.2g}")


def rate_change(name, s, n, classic):
    """1 kHz for 2 s, then 100 Hz: 8 intervals at the new rate are long gaps
    (10 periods, beyond bridge_max + 1.5), then the period is learned again
    and every later sample is integrated; nothing is lost."""
    eq = lambda what, a, b: check(name, what, a == b, f"({a} != {b})")
    samples = int(s["sim.samples"])
    delivered(name, s, n)
    eq("period learned again: 10 000 us", int(n["node.period_us"]), 10000)
    eq("the 8 intervals before that were long gaps", int(n["node.gaps_long"]), 8)
    eq("no gap bridged", int(n["node.gaps_bridged"]), 0)
    q_node = quat(n, "node.q_last")
    off = live_offline(name, s, q_node)
    e_node = errvec(quat(s, "truth.q_last"), q_node)
    err = norm(e_node)
    extra = ""
    if not classic:
        # Each FD delta-angle covers its own interval, so across a long gap only
        # the restart's coning term is lost: at most (1/12) |dtheta|^2 per gap,
        # |dtheta| <= Omega sin(alpha) h for the default cone (scenario.c: 1 deg,
        # 10.0123 Hz) at h = 10 ms. The rest is the algorithm's own error.
        bound = 8 * (2 * math.pi * 10.0123 * math.sin(math.radians(1.0)) * 0.01) ** 2 / 12
        impl = norm([a - b for a, b in zip(e_node, vec(s, "ref.e_wire"))])
        check(name, f"FD: within 8 coning terms ({bound:.2g} rad) of the algorithm's double result",
              impl <= bound, f"({impl:.3g} rad)")
        extra = f", {impl:.3g} off the algorithm's double result (8 restarts' coning terms, bound {bound:.2g})"
    lines.append(f"{name:24s} {samples} samples (1 kHz, then 100 Hz): period {n['node.period_us']} us after"
                 f" {n['node.period_changes']} change, long gaps {n['node.gaps_long']}; error vs truth {err:.3g} rad"
                 f"{' (classic: the 8 long gaps are not integrated across)' if classic else extra}; live = offline node to {off:.2g}")


def lcm_health(name, n):
    """The recorded case's LCM log is whole and its last VERSOR_HEALTH closes both
    accounts and carries every counter of the node's exit report."""
    recorded.append(name)
    checks, health = vl.recorded_health_checks(os.path.join(out, name + ".lcmlog"), n)
    for ok, what in checks:
        check(name, what, ok)
    if not health:
        return
    h = health[-1]
    lines.append(f"{name:24s} LCM: last of {len(health)} VERSOR_HEALTH = exit report, every field"
                 f" (samples_in {h.samples_in}, lost {h.samples_lost}, bridged {h.gaps_bridged},"
                 f" long gaps {h.gaps_long}, invalid periods {h.invalid_periods},"
                 f" period {h.period_us} us after {h.period_changes} change)")


def throughput(name, s, n):
    rate_sim, rate_node = num(s, "sim.samples_per_s"), num(n, "node.samples_per_s")
    lines.append(f"{name:24s} sim {rate_sim:.0f} samples/s, node {rate_node:.0f} samples/s over {n['node.busy_s']} s,"
                 f" kernel drops {n['node.kernel_drops']}, node CPU {n['node.cpu_us_per_sample']} us/sample"
                 f" (library {float(n['node.logic_ns_per_sample']) / 1000:.1f} us), latency mean {n['node.latency_mean_us']} us"
                 f" worst {n['node.latency_worst_us']} us")
    return rate_sim, rate_node


for name, classic in (("acc_classic", True), ("acc_fd", False)):
    s, n = case_files(name)
    if s:
        common(name, s, n)
        accuracy(name, s, n, classic)

for name, classic in (("rate_change_classic", True), ("rate_change_fd", False)):
    s, n = case_files(name)
    if s:
        common(name, s, n, period_changes=1)
        rate_change(name, s, n, classic)
        lcm_health(name, n)

s, n = case_files("replay_fd")
if s:
    name = "replay_fd"
    common(name, s, n)
    check(name, "every sample used", int(n["node.samples_ok"]) == int(s["sim.samples"]))
    check(name, "truth for every row that has one",
          int(s["sim.truth_published"]) == int(s["sim.samples"]) - int(s["sim.samples_without_truth"]),
          f"({s['sim.truth_published']} + {s['sim.samples_without_truth']} != {s['sim.samples']})")
    check(name, "the recording's truth has gaps (NaN rows)", int(s["sim.samples_without_truth"]) > 0)
    check(name, "node period = the file's 3500 us", n["node.period_us"] == "3500", f"({n['node.period_us']})")
    q_node = quat(n, "node.q_last")
    off = angle(quat(s, "ref.q_offline_node_last"), q_node)
    check(name, "live node = library on the same frames offline", off <= 1e-6, f"({off:.3g})")
    if s.get("truth.has_last") == "1":
        e_node = errvec(quat(s, "truth.q_last"), q_node)
        e_w = vec(s, "ref.e_wire")
        impl = norm([a - b for a, b in zip(e_node, e_w)])
        check(name, "node = the algorithm's double result on the same input (1e-5 rad)", impl <= 1e-5, f"({impl:.3g})")
        lines.append(f"{name:24s} {s['sim.samples']} samples at 285.714 Hz ({s['sim.samples_without_truth']} without truth):"
                     f" gyro-only drift against the optical reference {norm(e_node):.3g} rad"
                     f" ({math.degrees(norm(e_node)):.3g} deg) after {float(s['truth.last_time_us']) * 1e-6:.0f} s;"
                     f" node - double reference {impl:.2g} rad")

names = sorted(f[:-4] for f in os.listdir(out) if f.startswith("fault_") and f.endswith(".sim"))
check("faults", "fault cases ran", len(names) >= 12, f"({len(names)})")
for name in names:
    s, n = case_files(name)
    if s:
        common(name, s, n)
        faults(name, s, n)
        if name.endswith("_all"):
            lcm_health(name, n)

check("lcm", "the 4 recorded cases' VERSOR_HEALTH checked", len(recorded) == 4, f"({recorded})")


def tp_case(name):
    s, n = case_files(name)
    if not s:
        return None
    common(name, s, n)
    check(name, "every sample processed", int(n["node.samples_ok"]) == int(s["sim.samples"]),
          f"({n['node.samples_ok']} != {s['sim.samples']})")
    rs, rn = throughput(name, s, n)
    return rs, rn, float(n["node.latency_mean_us"])


def attempts(prefix):
    return sorted(f[:-4] for f in os.listdir(out) if f.startswith(prefix) and f.endswith(".sim"))


# Input paced at 10 000/s: the node keeps up when it matches that rate with a
# bounded backlog (mean latency well below the run's length). Best attempt.
res = [r for r in (tp_case(a) for a in attempts("tp_fd_10k_") if a != "tp_fd_10k_lcm1") if r]
ok10k = [r for r in res if r[0] >= 9500 and r[1] >= 9500 and r[2] < 200000]
check("tp_fd_10k", "an attempt with input and node >= 9500 samples/s and mean latency < 200 ms", len(ok10k) > 0,
      f"({[(round(a), round(b), round(c)) for a, b, c in res]})")
res = [r for r in (tp_case(a) for a in attempts("tp_fd_max_")) if r]
best = max((r[1] for r in res), default=0.0)
check("tp_fd_max", "node sustained >= 10000 samples/s unpaced (best attempt)", best >= 10000, f"({best:.0f})")
for name in ("tp_fd_10k_lcm1", "tp_classic_max"):
    tp_case(name)
lines.append(f"{'throughput':24s} highest sustained (CAN FD, unpaced input, no kernel drops): {best:.0f} samples/s")

print("\n".join(lines))
if failures:
    print(f"e2e: {len(failures)} check(s) FAILED:")
    print("\n".join("  " + f for f in failures))
    sys.exit(1)
print("e2e: all checks passed")
