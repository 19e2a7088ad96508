#!/usr/bin/env python3
"""Judges the hostile-traffic runs of host_sim/tests/hostile.sh: the node's
final counters against what versor-hostile injected, class by class, exactly;
the valid stream intact (every frame used, every sample integrated, the same
final attitude as the library's node run offline on the simulator's own
frames); every published attitude finite and unit; the node alive until the
signal and exit status 0 after it; the node's last VERSOR_HEALTH (recorded in
OUTDIR/<bus>.lcmlog) closes its frame and samples accounts and equals its
exit report, every field.
Prints the comparison table (also written to OUTDIR/summary.md) and exits
non-zero on any failure."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import versor_lcm as vl  # noqa: E402  (the LCM types and the frame account)

out = sys.argv[1]
failures = []
rows = []


def kv(path):
    d, att = {}, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith("att "):
                att.append(line)
            elif "=" in line:
                k, v = line.split("=", 1)
                d[k] = v
    return d, att


def check(bus, what, ok, detail=""):
    if not ok:
        failures.append(f"{bus}: {what} {detail}")


def quat(text):
    return [float(x) for x in text.split(",")]


def angle(a, b):
    """Rotation angle between unit quaternions a and b (q and -q equal), by atan2."""
    w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    x = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2]
    y = a[0] * b[2] - a[2] * b[0] - a[3] * b[1] + a[1] * b[3]
    z = a[0] * b[3] - a[3] * b[0] - a[1] * b[2] + a[2] * b[1]
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


for bus in ("classic", "fd"):
    try:
        n, att = kv(os.path.join(out, bus + ".node"))
        s, _ = kv(os.path.join(out, bus + ".sim"))
        h, _ = kv(os.path.join(out, bus + ".hostile"))
    except OSError as e:
        failures.append(f"{bus}: missing report: {e}")
        continue
    g = lambda d, k: int(d.get(k, "-1"))
    eq = lambda what, a, b: check(bus, what, a == b, f"(node {a} != expected {b})")
    # processes
    eq("node alive until the signal", g(n, "node.alive_before_signal"), 1)
    eq("node exit status after SIG" + n.get("node.signal", "?"), g(n, "node.rc"), 0)
    eq("simulator exit status", g(s, "sim.rc"), 0)
    eq("hostile exit status", g(h, "hostile.rc"), 0)
    eq("simulator send failures", g(s, "sim.send_failed"), 0)
    eq("hostile send failures", g(h, "hostile.send_failed"), 0)
    eq("kernel drops at the node (counts would not be exact)", g(n, "node.kernel_drops"), 0)
    check(bus, "the flood ran", g(h, "hostile.bursts") > 0 and g(h, "hostile.frames_sent") > 0)
    check(bus, "the flood saw the stream (replays possible)", g(h, "hostile.stream_frames_seen") > 0)
    # transport: every frame sent reached the node (CAN FD frames are never
    # delivered to a classic socket)
    filtered = g(h, "hostile.fd_filtered") if bus == "classic" else 0
    eq("frames read = stream + hostile (- CAN FD at a classic node)", g(n, "node.socket_frames"),
       g(s, "sim.frames_sent") + g(h, "hostile.frames_sent") - filtered)
    eq("assembler saw every frame read", g(n, "node.frames_rx"), g(n, "node.socket_frames"))
    eq("frames_rx = used + rejected + pending", g(n, "node.frames_rx"),
       g(n, "node.frames_used") + g(n, "node.frames_rejected") + g(n, "node.frames_pending"))
    # a replayed TIME frame that arrives in the last assembler timeout is still
    # pending (a partial sample) when the node stops: it is accounted there
    pending = g(n, "node.frames_pending")
    # each reject class exactly as injected
    for cls in ("unknown_id", "bad_len", "bad_crc", "wrong_format", "err_frames", "rtr_frames"):
        eq(cls + " = injected", g(n, "node." + cls), g(h, "hostile." + cls))
    eq("bad_counter", g(n, "node.bad_counter"), 0)
    replays = g(h, "hostile.replays")
    if bus == "classic":
        # Every replayed and every stream frame is a duplicate, part of an
        # incomplete sample (a stale TIME frame's own slot), pending, or used;
        # which one a replay ends in is timing, the sum is exact. A stale
        # TIME frame never costs a stream sample: its counter is 7 ahead of
        # the stream's (no live sample has it), the stream's own TIME with a
        # new seq supersedes it, and when all four slots are in use the
        # assembler gives up the partial slot started longest ago, a stale
        # one, not the sample being assembled (it used to give up the
        # smallest key, the live sample: one lost in about one run in four;
        # tests/test_can.c asm_slot_pressure_stale).
        landed = g(n, "node.duplicates") + g(n, "node.incomplete_frames") + pending
        eq("replayed + stream frames = duplicates + incomplete + pending + used", landed + g(n, "node.frames_used"),
           replays + g(s, "sim.frames_sent"))
        eq("every stream frame used", g(n, "node.frames_used"), g(s, "sim.frames_sent"))
    else:
        eq("nothing pending (one frame a sample)", pending, 0)
        landed = g(n, "node.duplicates") + g(n, "node.dup_samples") + g(n, "node.time_backwards")
        eq("duplicates + duplicate samples + time backwards = replays", landed, replays)
        # a replayed frame that reached the node as a sample is "used" by the
        # assembler, then dropped as dup/backwards
        eq("every stream frame used", g(n, "node.frames_used"),
           g(s, "sim.frames_sent") + g(n, "node.dup_samples") + g(n, "node.time_backwards"))
    # the valid stream is intact
    lost = g(n, "node.samples_lost")
    eq("samples lost", lost, 0)
    eq("samples ok + lost = samples sent", g(n, "node.samples_ok") + lost, g(s, "sim.samples"))
    eq("records = samples ok", g(n, "node.records"), g(n, "node.samples_ok"))
    # the flood's replays and garbage never make the node learn its period again
    for k in ("node.numeric_faults", "node.att_rejected", "node.samples_invalid", "node.queue_overruns",
              "node.output_overruns", "node.read_errors", "node.period_changes"):
        eq(k, g(n, k), 0)
    eq("last seq", n.get("node.last_seq"), s.get("truth.last_seq"))
    # published attitude: finite, unit, one line per record
    bad = 0
    for line in att:
        q = quat(line.split(" q=")[1].split()[0])
        if not all(math.isfinite(x) for x in q) or abs(math.sqrt(sum(x * x for x in q)) - 1.0) > 1e-5:
            bad += 1
    eq("attitude records printed", len(att), g(n, "node.records"))
    eq("non-finite or non-unit attitudes", bad, 0)
    d = float("nan")
    if "node.q_last" in n and "ref.q_offline_node_last" in s:
        d = angle(quat(n["node.q_last"]), quat(s["ref.q_offline_node_last"]))
    # nothing lost: the same attitude to rounding (the node's own float steps)
    check(bus, "final attitude = the library node run offline on the stream alone",
          d <= 1e-6, f"({d:.3g} rad)")
    st = n.get("node.status")
    check(bus, "final status valid", st == "valid", f"({st})")
    # the last VERSOR_HEALTH the node published: both accounts, every field = the exit report
    checks, health = vl.recorded_health_checks(os.path.join(out, bus + ".lcmlog"), n)
    for ok, what in checks:
        check(bus, what, ok)
    account = "-"
    if health:
        account = "closes" if vl.health_account(health[-1], n)[0] else "**does not close**"
    rows.append(
        f"| {bus} | {h.get('hostile.frames_sent')} in {h.get('hostile.bursts')} bursts of {h.get('hostile.burst_size')}"
        f" | {h.get('hostile.unknown_id')} / {n.get('node.unknown_id')}"
        f" | {h.get('hostile.bad_len')} / {n.get('node.bad_len')}"
        f" | {h.get('hostile.bad_crc')} / {n.get('node.bad_crc')}"
        f" | {h.get('hostile.wrong_format')} / {n.get('node.wrong_format')}"
        f" | {h.get('hostile.err_frames')} / {n.get('node.err_frames')}"
        f" | {h.get('hostile.rtr_frames')} / {n.get('node.rtr_frames')}"
        f" | {filtered if bus == 'classic' else '-'} / {'0 read' if bus == 'classic' else '-'}"
        f" | {replays} ({h.get('hostile.dups')} dup + {h.get('hostile.stale')} stale) / {landed}"
        f" ({n.get('node.duplicates')} dup + "
        + (f"{n.get('node.incomplete_frames')} incomplete" if bus == "classic" else
           f"{n.get('node.dup_samples')} dup samples + {n.get('node.time_backwards')} backwards")
        + f") | {s.get('sim.samples')} / {n.get('node.samples_ok')} | {d:.2g} rad | {n.get('node.status')}, rc {n.get('node.rc')}"
        f" | {account} |")

table = ["| bus | hostile frames | unknown id | bad length | bad CRC | wrong format | error frames | remote | "
         "CAN FD at classic | replays (dup + stale) | stream samples / ok | final q vs offline node | end | "
         "LCM frame account |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"] + rows
text = "Injected / counted by the node:\n\n" + "\n".join(table) + "\n"
with open(os.path.join(out, "summary.md"), "w") as f:
    f.write(text)
print(text)
if failures:
    print("hostile: FAILED")
    for x in failures:
        print("  " + x)
    sys.exit(1)
print("hostile: all checks passed")
