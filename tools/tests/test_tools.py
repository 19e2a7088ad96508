#!/usr/bin/env python3
"""test_tools.py: tests of the versor LCM tools (`make test-tools`).

Runs itself inside a private network namespace (tools/tests/netns.sh) so all
LCM traffic stays there, then checks:
  - the quaternion / Euler / error helpers of versor_lcm on known values;
  - C -> LCM -> Python: host_sim/telemetry.c (through tel_publish) publishes
    one record of each type, a Python subscriber checks every field;
  - versor-monitor --once on the live bus while tel_publish runs;
  - a fresh synthetic run recorded by the real lcm-logger (make-test-log.py);
  - lcm-logplayer replays the committed log to versor-monitor --once;
  - on that fresh log and on the committed tests/data/tools-test.lcmlog:
    versor-monitor --log, lcmlog2csv (joined and --channels) and plot-run,
    checked for content: row counts, joined fraction, finite unit
    quaternions, the known perturbation of the synthetic run, PNG header/size;
  - tools that must fail do: a log without attitude, undecodable messages;
  - hostile logs: a payload cut short, seqs repeated by a restart, a zero
    quaternion, and missing / directory / text / binary inputs and CSVs
    without plot-run's columns or with a cell that is no number (exit 2, one line);
  - a restart whose second run lacks one truth record: that attitude stays
    unjoined in lcmlog2csv and plot-run (no 91 deg error from the other
    run's truth of its seq), the others join their own run's truth, and
    every row lcmlog2csv writes has its own run's IMU sample; sim-summary's
    error is over every attitude record, each with its own run's truth;
  - plot-run's yaw panel: estimate and truth across +-180 deg (starting on
    opposite sides, the truth joined only later) drawn 1 deg apart, not 359;
  - the monitor's join buffer: a waiting attitude never pairs with another
    run's truth of its seq; after 5000 unjoined records the newest wait and
    100 new pairs join; a waiting record repeated is counted as dropped;
  - the frame account of VERSOR_HEALTH (received = used + pending + rejected):
    the monitor's frames line closes on the fresh and the committed log, says
    UNACCOUNTED n on health messages that do not close, and sim-summary
    --check fails on those and on a node exit report that differs;
  - the samples account of VERSOR_HEALTH (in = ok + duplicate + time
    backwards + invalid) on the monitor's samples line, and sim-summary
    --check comparing every other counter with the node's exit report
    (failing on one that differs or is missing);
  - sim-summary --check's samples account: sent = ok + invalid + lost (a
    repeat is no sample sent; a time_backwards may be one with a new seq;
    the seqs a resync onto old samples made the node count twice come off;
    the seqs sent before the first the node received are lost, counted from
    node.first_seq when node.out has it, not from a late recorder's log);
  - logs cut short (in the sync word, the header, the channel name, the
    data, at an event boundary) and damaged in the middle (garbage, half an
    event, zeros at the end, a channel name that is not UTF-8): every tool
    warns in one line, keeps its output for the whole events, exits 0;
  - lcm-spy: the types jar holds versor/*.class, lcm-spy loads the 5 types,
    and (when Xvfb is there) opens its window and survives live traffic.
Last line: "N passed, N failed".
"""

import argparse
import csv
import importlib.machinery
import importlib.util
import math
import os
import re
import select
import struct
import subprocess
import sys
import threading
import time
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.dirname(HERE)
ROOT = os.path.dirname(TOOLS)
sys.path.insert(0, TOOLS)
import versor_lcm as V  # noqa: E402
import numpy as np  # noqa: E402  (in .venv, which versor_lcm re-executes into)

spec = importlib.util.spec_from_file_location("make_test_log", os.path.join(HERE, "make-test-log.py"))
MTL = importlib.util.module_from_spec(spec)
spec.loader.exec_module(MTL)

PY = sys.executable
passed = 0
failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
        print("  ok    %s" % name)
    else:
        failed += 1
        print("  FAIL  %s%s" % (name, ("  (" + detail + ")") if detail else ""))
    sys.stdout.flush()
    return cond


def tool(name, *args, timeout=60):
    return subprocess.run([PY, os.path.join(TOOLS, name)] + list(args), capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT)


def near(a, b, tol):
    return a is not None and b is not None and abs(a - b) <= tol


def want_frames_line(h):
    """The monitor's frames line for node_health_t h, worked out here from the field names."""
    rej = (h.rx_bad_crc, h.rx_bad_length, h.rx_unknown_id, h.rx_wrong_format, h.rx_error_frames,
           h.rx_remote_frames, h.rx_bad_counter, h.rx_duplicate, h.rx_incomplete_frames)
    left = h.frames_received - h.frames_used - h.frames_pending - sum(rej)
    return ("frames        : received %d = used %d + pending %d + rejected %d (crc %d, length %d, id %d, "
            "format %d, error %d, remote %d, counter %d, duplicate %d, incomplete %d)"
            % ((h.frames_received, h.frames_used, h.frames_pending, sum(rej)) + rej)
            + ("  UNACCOUNTED %d" % left if left else ""))


def want_samples_line(h):
    """The monitor's samples line for node_health_t h, worked out here from the field names."""
    parts = (h.samples_ok, h.samples_duplicate, h.rx_time_backwards, h.samples_invalid)
    left = h.samples_in - sum(parts)
    return ("samples       : in %d = ok %d + duplicate %d + time backwards %d + invalid %d" % ((h.samples_in,) + parts)
            + ("  UNACCOUNTED %d" % left if left else ""))


def samples_lines(out):
    return [x for x in out.splitlines() if x.startswith("samples       :")]


def frames_lines(out):
    return [line for line in out.splitlines() if line.startswith("frames        :")]


# ---- helpers ---------------------------------------------------------------

def test_helpers():
    print("versor_lcm helpers")
    r, p, y = 0.3, -0.4, 2.9
    q = V.qmul(V.qmul(MTL.axis_angle((0, 0, 1), y), MTL.axis_angle((0, 1, 0), p)),
               MTL.axis_angle((1, 0, 0), r))
    e = V.euler_zyx(q)
    check("euler_zyx inverts Rz(yaw) Ry(pitch) Rx(roll)",
          all(near(a, b, 1e-12) for a, b in zip(e, (r, p, y))), str(e))
    check("euler_zyx(-q) == euler_zyx(q)",
          all(near(a, b, 1e-12) for a, b in zip(V.euler_zyx(tuple(-c for c in q)), e)))
    d = MTL.axis_angle((0.6, 0.0, 0.8), 0.25)
    check("error_angle(q d, q) = |d| ", near(V.error_angle(V.qmul(q, d), q), 0.25, 1e-12))
    check("error_angle(-(q d), q) = |d| (q ~ -q)",
          near(V.error_angle(tuple(-c for c in V.qmul(q, d)), q), 0.25, 1e-12))
    check("error_angle(q, q) = 0", V.error_angle(q, q) < 1e-7)
    # i j = k (Hamilton)
    check("qmul is Hamilton (i j = k)", V.qmul((0, 1, 0, 0), (0, 0, 1, 0)) == (0, 0, 0, 1))
    check("euler_zyx of a zero quaternion is NaN, no exception",
          all(math.isnan(x) for x in V.euler_zyx((0.0, 0.0, 0.0, 0.0))))


# ---- live LCM --------------------------------------------------------------

def test_telemetry_roundtrip(tel_publish):
    print("C telemetry -> LCM -> Python")
    lc = V.lcm.LCM()
    got = {ch: [] for ch in V.CHANNELS}

    def handler(ch, data):
        got[ch].append(V.decode(ch, data))

    lc.subscribe("VERSOR_.*", handler)
    stop = threading.Event()

    def loop():
        while not stop.is_set():
            lc.handle_timeout(50)

    th = threading.Thread(target=loop)
    th.start()
    t_before = int(time.time() * 1e6)
    n = 5
    r = subprocess.run([tel_publish, str(n), "5"], capture_output=True, text=True, timeout=30)
    t_after = int(time.time() * 1e6)
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and not (got[V.CH_SIM] and len(got[V.CH_ATTITUDE]) >= n):
        time.sleep(0.02)
    stop.set()
    th.join()
    check("tel_publish exits 0", r.returncode == 0, r.stderr.strip())
    for ch, want in ((V.CH_ATTITUDE, n), (V.CH_TRUTH, n), (V.CH_IMU, n), (V.CH_HEALTH, 1), (V.CH_SIM, 1)):
        check("%s: %d messages received and decoded" % (ch, want),
              len(got[ch]) == want and all(m is not None for m in got[ch]), "got %d" % len(got[ch]))
    f32 = lambda x: struct.unpack("f", struct.pack("f", x))[0]  # noqa: E731
    axis = (1 / 3, 2 / 3, 2 / 3)
    ok_att = ok_tru = ok_imu = ok_time = True
    for i in range(min(n, len(got[V.CH_ATTITUDE]), len(got[V.CH_TRUTH]), len(got[V.CH_IMU]))):
        a, t, s = got[V.CH_ATTITUDE][i], got[V.CH_TRUTH][i], got[V.CH_IMU][i]
        seq, ts = 100 + i, 1000000 + 10000 * i
        h = 0.5 * 0.05 * i
        qt = (math.cos(h), math.sin(h) * axis[0], math.sin(h) * axis[1], math.sin(h) * axis[2])
        ok_tru &= (t.seq == seq and t.sample_time_us == ts
                   and all(near(x, y, 1e-15) for x, y in zip(t.q, qt))
                   and list(t.omega) == [0.1, -0.2, 0.3])
        ok_att &= (a.seq == seq and a.sample_time_us == ts and a.status == i % 3
                   and list(a.q) == [f32(x) for x in qt]
                   and list(a.rate) == [f32(0.1), f32(-0.2), f32(0.3)])
        ok_imu &= (s.seq == seq and s.sample_time_us == ts and s.flags == i
                   and list(s.gyro) == [f32(0.1), f32(-0.2), f32(0.3)]
                   and list(s.accel) == [0.0, 0.0, f32(-9.80665)]
                   and (s.has_mag == 1 and list(s.mag) == [20.0, 0.0, 45.0]
                        if i % 2 == 0 else s.has_mag == 0 and list(s.mag) == [0.0, 0.0, 0.0]))
        ok_time &= all(t_before <= m.utime <= t_after for m in (a, t, s))
    check("truth_t fields (seq, time, double q, omega)", ok_tru)
    check("attitude_t fields (seq, time, float q, rate, status)", ok_att)
    check("imu_sample_t fields (gyro, accel, mag / has_mag, flags)", ok_imu)
    check("utime is the publish wall time", ok_time)
    if got[V.CH_HEALTH]:
        h = got[V.CH_HEALTH][0]
        check("node_health_t: every counter in declaration order",
              [getattr(h, f) for f in V.HEALTH_FIELDS] == [1000 * (k + 1) + n for k in range(len(V.HEALTH_FIELDS))])
    if got[V.CH_SIM]:
        s = got[V.CH_SIM][0]
        check("sim_status_t fields", (s.scenario, s.sim_time, s.frames_sent, s.samples_sent,
                                      s.faults_injected, s.done) == ("telemetry-selftest", 0.01 * n, 3 * n, n, 7, 1))


def test_monitor_live(tel_publish):
    print("versor-monitor --once on the live bus")
    mon = subprocess.Popen([PY, os.path.join(TOOLS, "versor-monitor"), "--once", "--timeout", "15",
                            "--settle", "1.5"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)  # the monitor subscribes; it prints 1.5 s after the first attitude
    pub = subprocess.run([tel_publish, "40", "10"], capture_output=True, text=True, timeout=30)
    try:
        out, err = mon.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        mon.kill()
        out, err = mon.communicate()
    check("publisher ran", pub.returncode == 0, pub.stderr.strip())
    check("monitor --once exits 0 after attitude", mon.returncode == 0, err.strip())
    check("monitor shows the last attitude (seq 139)", "attitude      : seq 139" in out, out[:300])
    m = re.search(r"error \(deg\)   : last ([0-9.]+).*joined (\d+)", out)
    check("monitor joins truth by seq: error ~0 (float rounding only)",
          m is not None and float(m.group(1)) < 1e-4 and int(m.group(2)) == 40, m.group(0) if m else out)
    m = re.search(r"messages      : attitude (\d+) @ ([0-9.]+) Hz", out)
    check("monitor counts all 40 attitudes at ~100 Hz",
          m is not None and int(m.group(1)) == 40 and 40.0 < float(m.group(2)) < 150.0, m.group(0) if m else "")
    check("monitor shows health and simulator status",
          "rx_bad_crc" in out and "scenario telemetry-selftest" in out)
    h = V.versor.node_health_t()
    for k, f in enumerate(V.HEALTH_FIELDS):
        setattr(h, f, 1000 * (k + 1) + 40)
    check("monitor shows tel_publish's frame account, which does not close: UNACCOUNTED",
          frames_lines(out) == [want_frames_line(h)] and "UNACCOUNTED -" in want_frames_line(h),
          "%s, want %s" % (frames_lines(out), want_frames_line(h)))
    check("monitor shows tel_publish's samples account, which does not close: UNACCOUNTED",
          samples_lines(out) == [want_samples_line(h)] and "UNACCOUNTED -" in want_samples_line(h),
          "%s, want %s" % (samples_lines(out), want_samples_line(h)))
    r = subprocess.run([PY, os.path.join(TOOLS, "versor-monitor"), "--once", "--timeout", "0.5"],
                       capture_output=True, text=True, timeout=20)
    check("monitor --once exits 1 when nothing arrives", r.returncode == 1, r.stderr.strip())


def make_fresh_log(workdir, lcm_logger):
    print("synthetic run recorded by lcm-logger")
    out = os.path.join(workdir, "fresh.lcmlog")
    r = subprocess.run([PY, os.path.join(HERE, "make-test-log.py"), "--lcm-logger", lcm_logger, "-o", out],
                       capture_output=True, text=True, timeout=60)
    check("make-test-log.py records a log with lcm-logger", r.returncode == 0 and os.path.exists(out),
          (r.stdout + r.stderr).strip())
    return out


def test_replay(log, lcm_logplayer):
    print("lcm-logplayer replay watched by versor-monitor --once")
    speed = 2.0
    t_first = t_last = None
    for ts, _, _ in V.read_log(log):
        t_first = ts if t_first is None else t_first
        t_last = ts
    replay_s = (t_last - t_first) * 1e-6 / speed if t_first is not None else 0.0
    settle = replay_s + 2.0
    mon = subprocess.Popen([PY, os.path.join(TOOLS, "versor-monitor"), "--once", "--timeout", "20",
                            "--settle", "%.1f" % settle], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    time.sleep(1.0)
    play = subprocess.run([lcm_logplayer, "-s", str(speed), log], capture_output=True, text=True,
                          timeout=replay_s + 60)
    try:
        out, err = mon.communicate(timeout=settle + 30)
    except subprocess.TimeoutExpired:
        mon.kill()
        out, err = mon.communicate()
    counts, sim, n_att, joinable = log_facts(log)
    check("lcm-logplayer replays the log", play.returncode == 0, play.stderr.strip())
    m = re.search(r"messages      : attitude (\d+) ", out)
    check("monitor receives every replayed attitude (%d)" % n_att,
          mon.returncode == 0 and m is not None and int(m.group(1)) == n_att, (m.group(0) if m else out) + err)
    m = re.search(r"error \(deg\)   : last ([0-9.]+).*joined (\d+)", out)
    check("monitor joins the replayed truth (%d pairs)" % joinable,
          m is not None and int(m.group(2)) == joinable, m.group(0) if m else out)
    if sim is not None and sim.scenario == MTL.SCENARIO and m:
        check("replayed error = the known perturbation",
              near(float(m.group(1)), math.degrees(MTL.PERTURB_RAD), 2e-5), m.group(0))


# ---- recorded logs ---------------------------------------------------------

def log_facts(path):
    counts, sim, att_seqs, truth_seqs = {}, None, [], set()
    for _, ch, msg in V.read_log(path):
        if msg is None:
            continue
        counts[ch] = counts.get(ch, 0) + 1
        if ch == V.CH_SIM:
            sim = msg
        elif ch == V.CH_ATTITUDE:
            att_seqs.append(msg.seq)
        elif ch == V.CH_TRUTH:
            truth_seqs.add(msg.seq)
    joinable = sum(1 for s in att_seqs if s in truth_seqs)
    return counts, sim, len(att_seqs), joinable


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def test_log(path, workdir, tag):
    print("tools on %s" % os.path.relpath(path, ROOT))
    counts, sim, n_att, joinable = log_facts(path)
    synthetic = sim is not None and sim.scenario == MTL.SCENARIO
    perturb_deg = math.degrees(MTL.PERTURB_RAD)
    check("%s: holds attitude and truth" % tag, n_att > 0 and counts.get(V.CH_TRUTH, 0) > 0, str(counts))

    # versor-monitor --log
    r = tool("versor-monitor", "--log", path, "--once")
    out = r.stdout
    check("%s: monitor --log exits 0" % tag, r.returncode == 0, r.stderr.strip())
    check("%s: monitor shows quaternion, Euler, rates, health, rates per channel" % tag,
          all(s in out for s in ("q_nb", "euler (deg)", "rate (rad/s)", "node health", "messages")), out[:400])
    m = re.search(r"messages      : attitude (\d+) @ ([0-9.]+) Hz\s+truth (\d+)", out)
    check("%s: monitor counts every attitude and truth message" % tag,
          m is not None and int(m.group(1)) == n_att and int(m.group(3)) == counts.get(V.CH_TRUTH, 0),
          m.group(0) if m else out)
    m = re.search(r"error \(deg\)   : last ([0-9.]+) \(seq \d+\)  mean ([0-9.]+)  rms ([0-9.]+)"
                  r"  max ([0-9.]+)  joined (\d+)", out)
    check("%s: monitor joins %d attitude/truth pairs by seq" % (tag, joinable),
          m is not None and int(m.group(5)) == joinable, m.group(0) if m else out)
    check("%s: monitor prints one error line, not also 'no pair'" % tag,
          out.count("error (deg)   :") == 1 and "no attitude/truth pair" not in out, out[-600:])
    last_health = [m for _, ch, m in V.read_log(path) if ch == V.CH_HEALTH and m is not None][-1:]
    check("%s: monitor's frames line closes (received = used + pending + rejected) on the last health" % tag,
          last_health and frames_lines(out) == [want_frames_line(last_health[0])]
          and "UNACCOUNTED" not in out and last_health[0].frames_received > 0,
          "%s, want %s" % (frames_lines(out), last_health and want_frames_line(last_health[0])))
    check("%s: monitor's samples line closes (in = ok + duplicate + time backwards + invalid) on the last health"
          % tag, last_health and samples_lines(out) == [want_samples_line(last_health[0])]
          and last_health[0].samples_in > 0,
          "%s, want %s" % (samples_lines(out), last_health and want_samples_line(last_health[0])))
    if synthetic and m:
        check("%s: monitor error = the known perturbation %.6f deg" % (tag, perturb_deg),
              all(near(float(m.group(k)), perturb_deg, 2e-5) for k in (1, 2, 3, 4)), m.group(0))
        mr = re.search(r"attitude \d+ @ ([0-9.]+) Hz", out)
        check("%s: monitor's attitude rate over the log ~ %g Hz" % (tag, MTL.RATE_HZ),
              mr is not None and 0.7 * MTL.RATE_HZ < float(mr.group(1)) < 1.3 * MTL.RATE_HZ, mr and mr.group(0))

    # an intact log: the tools' reader sees what LCM's sees, and no tool warns
    ev = V.lcm.EventLog(path, "r")
    lcm_events = [(e.timestamp, e.channel, e.data) for e in ev]
    ev.close()
    enc = lambda m: m.encode() if m is not None else None  # noqa: E731
    check("%s: read_log reads the events lcm.EventLog reads, in order (%d)" % (tag, len(lcm_events)),
          [(ts, ch, enc(m)) for ts, ch, m in V.read_log(path)]
          == [(ts, ch, enc(V.decode(ch, d))) for ts, ch, d in lcm_events]
          and os.path.getsize(path) == sum(28 + len(ch) + len(d) for _, ch, d in lcm_events))
    check("%s: monitor does not warn about a whole log" % tag, "warning" not in r.stderr, r.stderr.strip())

    # lcmlog2csv (joined)
    csv_path = os.path.join(workdir, tag + ".csv")
    r = tool("lcmlog2csv", path, "-o", csv_path)
    check("%s: lcmlog2csv exits 0" % tag, r.returncode == 0, r.stderr.strip())
    check("%s: lcmlog2csv does not warn about a whole log" % tag, "warning" not in r.stderr, r.stderr.strip())
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    check("%s: one CSV row per attitude message (%d)" % (tag, n_att), len(rows) == n_att, str(len(rows)))
    joined = [x for x in rows if x["error_deg"] != ""]
    frac = len(joined) / len(rows) if rows else 0.0
    check("%s: joined fraction %.3f = joinable seqs, >= 0.9" % (tag, frac),
          len(joined) == joinable and frac >= 0.9, "%d joined, %d joinable" % (len(joined), joinable))
    fl = lambda x, cols: [float(x[c]) for c in cols]  # noqa: E731
    qe = [fl(x, ("q_w", "q_x", "q_y", "q_z")) for x in rows]
    qt = [fl(x, ("qt_w", "qt_x", "qt_y", "qt_z")) for x in joined]
    unit = lambda q: all(math.isfinite(c) for c in q) and abs(math.sqrt(sum(c * c for c in q)) - 1) < 1e-5  # noqa: E731
    check("%s: estimated quaternions finite and unit" % tag, all(unit(q) for q in qe))
    check("%s: true quaternions finite and unit" % tag, all(unit(q) for q in qt))
    errs = [float(x["error_deg"]) for x in joined]
    check("%s: error_deg finite, in [0, 180]" % tag, all(0.0 <= e <= 180.0 for e in errs))
    recomputed = all(near(V.error_angle(a, b), math.radians(e), 1e-9) for a, b, e in
                     zip([fl(x, ("q_w", "q_x", "q_y", "q_z")) for x in joined], qt, errs))
    check("%s: error_deg = 2 atan2(|e_v|,|e_w|) of conj(q_true) q_est" % tag, recomputed)
    seqs = [int(x["seq"]) for x in rows]
    check("%s: rows in log order with increasing seq" % tag, seqs == sorted(seqs))
    if synthetic:
        check("%s: every exported error = the known perturbation %.6f deg" % (tag, perturb_deg),
              all(near(e, perturb_deg, 2e-5) for e in errs), "min %g max %g" % (min(errs), max(errs)))
        bad = 0
        for x in joined:
            t = (int(x["sample_time_us"]) - MTL.T0_US) * 1e-6
            q_true, omega = MTL.q_true_at(t)
            want = [math.degrees(a) for a in V.euler_zyx(q_true)]
            got = fl(x, ("roll_true_deg", "pitch_true_deg", "yaw_true_deg"))
            dyaw = (got[2] - want[2] + 180.0) % 360.0 - 180.0
            if not (near(got[0], want[0], 1e-9) and near(got[1], want[1], 1e-9) and abs(dyaw) < 1e-9):
                bad += 1
            if not all(near(a, b, 1e-12) for a, b in zip(fl(x, ("omega_true_x", "omega_true_y", "omega_true_z")), omega)):
                bad += 1
        check("%s: truth Euler angles and omega match the generator's trajectory" % tag, bad == 0, "%d bad" % bad)
        deg = [x for x in rows if int(x["status"]) == V.versor.attitude_t.STATUS_DEGRADED]
        check("%s: status column carries the 10 degraded samples" % tag, len(deg) == 10, str(len(deg)))
        check("%s: gyro/accel joined from VERSOR_IMU for every row" % tag,
              all(x["gyro_x"] != "" and x["accel_z"] != "" for x in rows))

    # lcmlog2csv --channels
    chdir = os.path.join(workdir, tag + "-channels")
    r = tool("lcmlog2csv", path, "--channels", chdir)
    ok = r.returncode == 0
    for ch, n in counts.items():
        p = os.path.join(chdir, ch + ".csv")
        ok &= os.path.exists(p) and sum(1 for _ in open(p)) == n + 1
    check("%s: --channels writes one raw CSV per channel, one row per message" % tag, ok, r.stderr.strip())
    with open(os.path.join(chdir, V.CH_HEALTH + ".csv")) as f:
        header = f.readline().strip().split(",")
    check("%s: raw health CSV has every node_health_t field" % tag,
          header == ["log_timestamp_us", "utime"] + V.HEALTH_FIELDS, str(header))

    # plot-run from the log and from the CSV
    for src, name in ((path, tag + ".png"), (csv_path, tag + "-from-csv.png")):
        png = os.path.join(workdir, name)
        r = tool("plot-run", src, "-o", png, timeout=120)
        size = png_size(png) if os.path.exists(png) else None
        check("%s: plot-run %s -> PNG %s, > 30 kB" % (tag, "log" if src == path else "CSV", size),
              r.returncode == 0 and size is not None and size[0] >= 800 and size[1] >= 600
              and os.path.getsize(png) > 30000, r.stderr.strip()[-300:])


def test_failures(workdir):
    print("tools refuse what they cannot show")
    empty = os.path.join(workdir, "no-attitude.lcmlog")
    log = V.lcm.EventLog(empty, "w", overwrite=True)
    h = V.versor.node_health_t()
    log.write_event(1000, V.CH_HEALTH, h.encode())
    a = V.versor.attitude_t()
    bogus = bytearray(a.encode())
    bogus[0] ^= 0xFF  # wrong fingerprint
    log.write_event(2000, V.CH_ATTITUDE, bytes(bogus))
    log.write_event(3000, "OTHER_CHANNEL", b"xyz")
    log.close()
    r = tool("versor-monitor", "--log", empty)
    check("monitor --log exits 1 without attitude", r.returncode == 1)
    check("monitor counts undecodable and foreign messages",
          "OTHER_CHANNEL=1" in r.stdout and "undecodable 1" in r.stdout, r.stdout[-300:])
    r = tool("lcmlog2csv", empty, "-o", os.path.join(workdir, "empty.csv"))
    check("lcmlog2csv exits 1 without attitude", r.returncode == 1)
    r = tool("plot-run", empty, "-o", os.path.join(workdir, "empty.png"))
    check("plot-run exits 1 without attitude", r.returncode == 1)
    for t in ("versor-monitor", "lcmlog2csv", "plot-run", "lcm-spy"):
        r = tool(t, "--help")
        check("%s --help" % t, r.returncode == 0 and len(r.stdout) > 200)


def _att(seq, t_us, q):
    a = V.versor.attitude_t()
    a.seq, a.sample_time_us, a.q, a.status = seq, t_us, list(q), 0
    return a


def _truth(seq, t_us, q):
    t = V.versor.truth_t()
    t.seq, t.sample_time_us, t.q = seq, t_us, list(q)
    return t


def test_hostile(workdir):
    print("hostile logs: a documented result, never a traceback or a wrong number")
    one_deg = (math.cos(math.radians(0.5)), math.sin(math.radians(0.5)), 0.0, 0.0)
    ninety = (math.cos(math.radians(45)), 0.0, 0.0, math.sin(math.radians(45)))
    # A node restarted mid-run: seqs 0-9 twice, at new times, the second run 90 deg off.
    path = os.path.join(workdir, "restart.lcmlog")
    log = V.lcm.EventLog(path, "w", overwrite=True)
    ts = 0
    for run, qt in ((0, (1.0, 0.0, 0.0, 0.0)), (1, ninety)):
        for s in range(10):
            t_us = (run * 100 + s) * 10000
            est = V.qmul(qt, one_deg)
            for ch, m in ((V.CH_TRUTH, _truth(s, t_us, qt)), (V.CH_ATTITUDE, _att(s, t_us, est))):
                ts += 1000
                log.write_event(ts, ch, m.encode())
    # a truncated attitude payload (right fingerprint, cut short) and a zero quaternion
    ts += 1000
    log.write_event(ts, V.CH_ATTITUDE, _att(50, 5000000, one_deg).encode()[:20])
    for ch, m in ((V.CH_TRUTH, _truth(60, 6000000, (1, 0, 0, 0))), (V.CH_ATTITUDE, _att(60, 6000000, (0, 0, 0, 0)))):
        ts += 1000
        log.write_event(ts, ch, m.encode())
    log.close()
    out = os.path.join(workdir, "restart.csv")
    r = tool("lcmlog2csv", path, "-o", out)
    rows = list(csv.DictReader(open(out))) if os.path.exists(out) else []
    errs = [float(x["error_deg"]) for x in rows if x["error_deg"] not in ("", "nan")]
    check("lcmlog2csv: a short payload is skipped, not a traceback", r.returncode == 0 and "Traceback" not in r.stderr,
          r.stderr[-300:])
    check("lcmlog2csv: repeated seqs join by sample_time_us (every error 1 deg, not 90)",
          len(errs) == 20 and all(abs(e - 1.0) < 1e-6 for e in errs), str(errs[:3]))
    check("lcmlog2csv: says the seqs repeat", "10 truth seqs occur more than once" in r.stderr, r.stderr)
    check("lcmlog2csv: a zero quaternion has no error angle (nan, not 0)",
          [x["error_deg"] for x in rows if x["seq"] == "60"] == ["nan"])
    r = tool("versor-monitor", "--log", path)
    check("monitor: counts the short payload as undecodable", r.returncode == 0 and "undecodable 1" in r.stdout,
          r.stdout[-300:] + r.stderr[-300:])
    check("monitor: the zero quaternion is left out of mean/rms/max and said so",
          "(1 with a zero or non-finite q: not in mean/rms/max)" in r.stdout and "max 1.000000" in r.stdout,
          r.stdout[-400:])
    r = tool("plot-run", path, "-o", os.path.join(workdir, "restart.png"))
    check("plot-run: draws the log", r.returncode == 0 and "Traceback" not in r.stderr, r.stderr[-300:])
    # unreadable inputs: one line and exit status 2, from every tool
    text = os.path.join(workdir, "not-a-log.txt")
    with open(text, "w") as f:
        f.write("seq,time\n1,2\n")
    binary = os.path.join(workdir, "not-a-log.bin")   # an ELF header and bytes that are not UTF-8
    with open(binary, "wb") as f:
        f.write(b"\x7fELF\x02\x01\x01\x00" + bytes(range(256)) * 4)
    columns = load_tool("lcmlog2csv").JOINED_COLUMNS
    header = ",".join(columns)
    partial = os.path.join(workdir, "partial.csv")   # the columns plot-run checked before, not the Euler ones
    with open(partial, "w") as f:
        f.write("sample_time_us,status,error_deg\n1,0,0.5\n")
    not_number = os.path.join(workdir, "not-a-number.csv")
    with open(not_number, "w") as f:
        f.write(header + "\n" + ",".join("0" for _ in columns) + "\n"
                + ",".join("x" if c == "yaw_true_deg" else "0" for c in columns) + "\n")
    short_row = os.path.join(workdir, "short-row.csv")
    with open(short_row, "w") as f:
        f.write(header + "\n1,0,0\n")
    cases = (("a missing file", os.path.join(workdir, "missing.lcmlog"), None), ("a directory", workdir, None),
             ("a text file", text, None), ("a binary file", binary, "not UTF-8 text"),
             ("a CSV without the Euler columns", partial, "no columns roll_deg, pitch_deg, yaw_deg, roll_true_deg"),
             ("a CSV with a cell that is not a number", not_number, "line 3: yaw_true_deg is 'x', not a number"),
             ("a CSV row shorter than its header", short_row, "line 2: status is missing, not a number"))
    for t in ("versor-monitor", "lcmlog2csv", "plot-run"):
        for what, arg, says in cases:
            a = ("--log", arg) if t == "versor-monitor" else (arg, "-o", os.path.join(workdir, "x.out"))
            r = tool(t, *a)
            check("%s: %s exits 2 with one line%s" % (t, what, " saying why" if says and t == "plot-run" else ""),
                  r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
                  and (t != "plot-run" or says is None or says in r.stderr),
                  "rc %d: %s" % (r.returncode, r.stderr[-200:]))


def _imu(seq, t_us, gyro):
    m = V.versor.imu_sample_t()
    m.seq, m.sample_time_us, m.gyro = seq, t_us, list(gyro)
    return m


def _rz(deg):
    h = math.radians(deg) / 2
    return (math.cos(h), 0.0, 0.0, math.sin(h))


def load_tool(name):
    """A tool script (no .py) imported as a module, to look at what it computes."""
    loader = importlib.machinery.SourceFileLoader(name.replace("-", "_"), os.path.join(TOOLS, name))
    mod = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(mod)
    return mod


def write_restart_log(path, missing=(1, 5)):
    """A node and simulator restarted mid-run: seqs 0-9 twice, at new times; run 1's truth
    is the identity, run 2's 90 deg of yaw, every estimate 1 deg off its own run's truth,
    every IMU sample's gyro_x the run's number (0, 1). Each sample is truth, attitude, IMU;
    the truth of missing (run, seq) is not there."""
    log = V.lcm.EventLog(path, "w", overwrite=True)
    ts = 0
    for run, qt in ((0, (1.0, 0.0, 0.0, 0.0)), (1, _rz(90))):
        for s in range(10):
            t_us = (run * 100 + s) * 10000
            msgs = [(V.CH_TRUTH, _truth(s, t_us, qt)), (V.CH_ATTITUDE, _att(s, t_us, V.qmul(qt, _rz(1)))),
                    (V.CH_IMU, _imu(s, t_us, (run, 0, 0)))]
            for ch, m in msgs[1:] if (run, s) == missing else msgs:
                ts += 1000
                log.write_event(ts, ch, m.encode())
    log.close()


def test_restart_joins(workdir):
    print("a restart: records join by seq and sample_time_us, never across runs")
    path = os.path.join(workdir, "restart-gap.lcmlog")
    write_restart_log(path)
    out = os.path.join(workdir, "restart-gap.csv")
    r = tool("lcmlog2csv", path, "-o", out)
    rows = list(csv.DictReader(open(out))) if os.path.exists(out) else []
    lone = [x for x in rows if x["seq"] == "5" and x["sample_time_us"] == "1050000"]
    errs = [float(x["error_deg"]) for x in rows if x["error_deg"] != ""]
    check("lcmlog2csv: an attitude whose seq has truth only at another time stays unjoined (not 91 deg)",
          r.returncode == 0 and len(rows) == 20 and len(lone) == 1 and lone[0]["error_deg"] == ""
          and lone[0]["qt_w"] == "", "rc %d, row %s" % (r.returncode, lone))
    check("lcmlog2csv: the other 19 rows join their own run's truth (every error 1 deg)",
          len(errs) == 19 and all(abs(e - 1.0) < 1e-5 for e in errs), str(errs))
    check("lcmlog2csv: says 19 of 20 joined and names the unjoined row a time mismatch",
          "20 attitude rows, 19 joined with truth (95.0%)" in r.stderr
          and "lcmlog2csv: 1 row without truth (time mismatch)" in r.stderr, r.stderr.strip())
    d = load_tool("plot-run").load_log(path)
    err = np.degrees(d["err"])
    check("plot-run: the same join (19 errors of 1 deg, the lone attitude without one)",
          int(np.isfinite(err).sum()) == 19 and np.all(np.abs(err[np.isfinite(err)] - 1.0) < 1e-5)
          and np.isnan(err[15]), str(err))
    gyro = [(int(x["sample_time_us"]) >= 1000000, x["gyro_x"]) for x in rows]
    check("lcmlog2csv: every row's IMU columns are its own run's sample (gyro_x 0, then 1)",
          gyro == [(False, "0.0")] * 10 + [(True, "1.0")] * 10, str(gyro))
    simdir = os.path.join(workdir, "restart-gap-sim")
    os.makedirs(simdir, exist_ok=True)
    write_restart_log(os.path.join(simdir, "run.lcmlog"))
    r = tool("sim-summary", "--dir", simdir)
    txt = os.path.join(simdir, "summary.txt")
    summary = open(txt).read() if os.path.exists(txt) else ""
    check("sim-summary: the error is over every attitude record joined by seq and time "
          "(RMS and max 1 deg over 19, not 91 deg)",
          r.returncode == 0 and "error:      RMS 1.0000 deg, max 1.0000 deg against truth (19 valid samples)" in summary
          and "20 attitude, 19 truth" in summary, "rc %d: %s" % (r.returncode, summary or r.stderr[-300:]))
    check("sim-summary: says the truth seqs repeat and one attitude had a time mismatch",
          "  restart?:   9 truth seqs occur more than once; 1 attitude record without truth (time mismatch: "
          "truth of the seq only at another sample_time_us)\n" in summary, summary)


def monitor_error(out):
    """(last, mean, rms, max, joined) of the monitor's error line, or None."""
    m = re.search(r"error \(deg\)   : last ([0-9.]+) \(seq \d+\)  mean ([0-9.]+)  rms ([0-9.]+)"
                  r"  max ([0-9.]+)  joined (\d+)", out)
    return tuple(float(x) for x in m.groups()[:4]) + (int(m.group(5)),) if m else None


def test_monitor_join(workdir):
    print("versor-monitor: the join buffer pairs by seq and time, drops the oldest, counts repeats")
    # run 1 lacks the truth of seq 5: its attitude waits while run 2's truth of seq 5 comes by
    path = os.path.join(workdir, "restart-wait.lcmlog")
    write_restart_log(path, missing=(0, 5))
    r = tool("versor-monitor", "--log", path)
    e = monitor_error(r.stdout)
    check("monitor: a waiting attitude does not pair with another run's truth of its seq (max 1 deg, not 89)",
          r.returncode == 0 and e is not None and near(e[3], 1.0, 1e-5) and e[4] == 19, str(e) + r.stderr[-300:])
    # 5000 attitudes without truth, then a restart: 100 attitude/truth pairs at seqs 0-99 again
    path = os.path.join(workdir, "evict.lcmlog")
    log = V.lcm.EventLog(path, "w", overwrite=True)
    ts = 0
    for s in range(5000):
        ts += 1000
        log.write_event(ts, V.CH_ATTITUDE, _att(s, s * 1000, (1, 0, 0, 0)).encode())
    for s in range(100):
        for ch, m in ((V.CH_ATTITUDE, _att(s, 10 ** 8 + s * 1000, (1, 0, 0, 0))),
                      (V.CH_TRUTH, _truth(s, 10 ** 8 + s * 1000, (1, 0, 0, 0)))):
            ts += 1000
            log.write_event(ts, ch, m.encode())
    log.close()
    r = tool("versor-monitor", "--log", path)
    e = monitor_error(r.stdout)
    check("monitor: the newest records wait, the oldest go: all 100 pairs after 5000 unjoined join",
          r.returncode == 0 and e is not None and e[4] == 100 and e[3] < 1e-6, str(e) + r.stdout[-300:])
    check("monitor: the join line counts the 905 oldest dropped (904 of 5000, one more by the first new attitude)",
          "join          : 905 records dropped unjoined (905 waited for their partner beyond the 4096 newest kept "
          "per side, 0 repeated by a later record of the same seq and sample_time_us)\n" in r.stdout, r.stdout[-500:])
    # an attitude sent twice before its truth: the second waits, the first is counted
    path = os.path.join(workdir, "repeat-wait.lcmlog")
    log = V.lcm.EventLog(path, "w", overwrite=True)
    for ts, (ch, m) in enumerate(((V.CH_ATTITUDE, _att(7, 70000, (1, 0, 0, 0))),
                                  (V.CH_ATTITUDE, _att(7, 70000, _rz(1))),
                                  (V.CH_TRUTH, _truth(7, 70000, (1, 0, 0, 0))))):
        log.write_event(1000 * (ts + 1), ch, m.encode())
    log.close()
    r = tool("versor-monitor", "--log", path)
    e = monitor_error(r.stdout)
    check("monitor: a waiting record repeated is counted as dropped, the later one joins",
          r.returncode == 0 and e is not None and e[4] == 1 and near(e[0], 1.0, 1e-5)
          and "join          : 1 records dropped unjoined (0 waited for their partner beyond the 4096 newest kept "
          "per side, 1 repeated by a later record of the same seq and sample_time_us)\n" in r.stdout,
          str(e) + r.stdout[-500:])


def test_yaw_wrap(workdir):
    print("plot-run: estimated and true yaw drawn together across +-180 deg")
    # truth yaw 179.5 deg + 0.02 deg a sample (past 180 at sample 25), the estimate 1 deg
    # ahead (so it starts at -179.5 deg, across the wrap), no truth for the first 20 samples
    path = os.path.join(workdir, "yaw180.lcmlog")
    log = V.lcm.EventLog(path, "w", overwrite=True)
    ts = 0
    for s in range(200):
        yaw = 179.5 + 0.02 * s
        msgs = [(V.CH_TRUTH, _truth(s, s * 10000, _rz(yaw))), (V.CH_ATTITUDE, _att(s, s * 10000, _rz(yaw + 1.0)))]
        for ch, m in msgs[1:] if s < 20 else msgs:
            ts += 1000
            log.write_event(ts, ch, m.encode())
    log.close()
    pr = load_tool("plot-run")
    figs = []
    close = pr.plt.close
    pr.plt.close = figs.append   # keep the figure plot() draws, to read its curves
    try:
        rc = pr.plot(pr.load_log(path), os.path.join(workdir, "yaw180.png"), "yaw180")
    finally:
        pr.plt.close = close
    yaw_ax = figs[0].axes[2] if figs and len(figs[0].axes) > 2 else None
    lines = [(ln.get_label(), np.asarray(ln.get_ydata(), float)) for ln in yaw_ax.get_lines()] if yaw_ax else []
    close(figs[0]) if figs else None
    got = dict(lines)
    tru, est = got.get("truth"), got.get("estimate")
    ok = rc == 0 and tru is not None and est is not None and len(est) == 200
    d = est[20:] - tru[20:] if ok else None
    check("yaw panel: the estimate is drawn 1 deg from the truth, not 359 (opposite sides of +-180)",
          ok and np.all(np.abs(d - 1.0) < 1e-3),
          "rc %s, est - truth %s" % (rc, "%.3f .. %.3f" % (d.min(), d.max()) if ok else lines))
    check("yaw panel: the truth unwrapped through 180 deg (179.9 .. 183.5, no jump)",
          ok and np.all(np.isnan(tru[:20])) and near(tru[20], 179.9, 1e-3) and near(tru[-1], 183.48, 1e-3)
          and np.all(np.abs(np.diff(tru[20:])) < 0.1), str(tru[18:23] if ok else lines))
    check("yaw panel: the estimate before the first truth continues into the rest (180.5 .. , no 360 deg step)",
          ok and near(est[0], 180.5, 1e-3) and np.all(np.abs(np.diff(est)) < 0.1),
          "starts %.3f, largest step %.3f" % (est[0], np.abs(np.diff(est)).max()) if ok else str(lines))


def _health(received, used, pending, **rejects):
    h = V.versor.node_health_t()
    h.frames_received, h.frames_used, h.frames_pending = received, used, pending
    for f, n in rejects.items():
        setattr(h, f, n)
    return h


NODE_OUT_KEYS = (("frames_received", "socket_frames"), ("frames_received", "frames_rx"),
                 ("frames_used", "frames_used"), ("frames_pending", "frames_pending"),
                 ("rx_bad_crc", "bad_crc"), ("rx_bad_length", "bad_len"), ("rx_unknown_id", "unknown_id"),
                 ("rx_wrong_format", "wrong_format"), ("rx_error_frames", "err_frames"),
                 ("rx_remote_frames", "rtr_frames"), ("rx_bad_counter", "bad_counter"),
                 ("rx_duplicate", "duplicates"), ("rx_incomplete_frames", "incomplete_frames"))


def test_frame_account(workdir):
    print("the frame account of VERSOR_HEALTH: closes, or UNACCOUNTED")
    good = _health(1013, 900, 3, rx_bad_crc=10, rx_bad_length=11, rx_unknown_id=12, rx_wrong_format=13,
                   rx_error_frames=14, rx_remote_frames=15, rx_bad_counter=16, rx_duplicate=17,
                   rx_incomplete_frames=2)
    cases = (("closes", good, 0),
             ("5 frames received that no class holds", _health(1000, 900, 3, rx_bad_crc=92), 5),
             ("2 frames more in the classes than received", _health(10, 8, 0, rx_duplicate=3, rx_unknown_id=1), -2))
    for n, (what, h, left) in enumerate(cases):
        path = os.path.join(workdir, "account-%d.lcmlog" % n)
        log = V.lcm.EventLog(path, "w", overwrite=True)
        log.write_event(1000, V.CH_TRUTH, _truth(0, 0, (1, 0, 0, 0)).encode())
        log.write_event(2000, V.CH_ATTITUDE, _att(0, 0, (1, 0, 0, 0)).encode())
        log.write_event(3000, V.CH_HEALTH, _health(1, 1, 0).encode())   # an earlier one that closes
        log.write_event(4000, V.CH_HEALTH, h.encode())
        log.close()
        r = tool("versor-monitor", "--log", path)
        lines = frames_lines(r.stdout)
        want = want_frames_line(h)
        check("%s: monitor's frames line %s" % (what, "closes" if not left else "ends in UNACCOUNTED %d" % left),
              r.returncode == 0 and lines == [want]
              and (want.endswith("  UNACCOUNTED %d" % left) if left else "UNACCOUNTED" not in r.stdout),
              "rc %d: %s, want %s" % (r.returncode, lines, want))
        # sim-summary --check on a run directory with this log and a node exit report of the same counters
        simdir = os.path.join(workdir, "account-%d-sim" % n)
        os.makedirs(simdir, exist_ok=True)
        os.replace(path, os.path.join(simdir, "run.lcmlog"))
        with open(os.path.join(simdir, "node.out"), "w") as f:
            for field, key in NODE_OUT_KEYS:
                f.write("node.%s=%d\n" % (key, getattr(h, field)))
            f.write("node.frames_rejected=%d\n" % (h.frames_received - h.frames_used - h.frames_pending - left))
        r = tool("sim-summary", "--dir", simdir, "--check")
        line = [x for x in r.stdout.splitlines() if "frame account closes" in x]
        check("%s: sim-summary --check's frame account check %s" % (
              what, "passes" if not left else "fails, saying UNACCOUNTED %d" % left),
              len(line) == 1 and line[0].startswith("  FAIL " if left else "  ok   ")
              and ("UNACCOUNTED %d" % left in line[0]) == bool(left) and "!=" not in line[0],
              "%s" % (line or r.stdout[-400:]))
    # the node's exit report differs in one class from a health message that closes
    simdir = os.path.join(workdir, "account-0-sim")
    node_out = os.path.join(simdir, "node.out")
    text = open(node_out).read().replace("node.bad_crc=10", "node.bad_crc=11")
    with open(node_out, "w") as f:
        f.write(text)
    r = tool("sim-summary", "--dir", simdir, "--check")
    line = [x for x in r.stdout.splitlines() if "frame account closes" in x]
    check("an account that closes but differs from the node's exit report (bad_crc 10 vs 11): sim-summary fails",
          len(line) == 1 and line[0].startswith("  FAIL ") and "rx_bad_crc 10 != node.bad_crc 11" in line[0],
          "%s" % (line or r.stdout[-400:]))


def node_report(h):
    """The exit report (node.out) of a node whose counters are those of node_health_t h."""
    lines = ["%s=%d" % (k, getattr(h, f)) for f, k in V.COUNTER_KEYS]
    lines += ["node.%s=%d" % (k, getattr(h, f)) for f, k in NODE_OUT_KEYS]
    rejected = sum(getattr(h, f) for _, f in V.FRAME_REJECTS)
    # a true mean of 61.96 us: the field truncates it to 61, the report line rounds it to 62.0
    lines += ["node.frames_rejected=%d" % rejected, "node.latency_mean_us=%.1f" % (h.mean_latency_us + 0.96)]
    return "\n".join(lines) + "\n"


def test_health_counters(workdir):
    print("VERSOR_HEALTH: the samples account and every counter against the node's exit report")
    fields = dict(samples_in=1000, samples_ok=990, samples_duplicate=3, rx_time_backwards=2, samples_invalid=5,
                  rx_incomplete=4, rx_counter_jump=6, rx_counter_skipped=9, rx_mag_late=1, rx_queue_overruns=2,
                  samples_clipped=7, samples_lost=8, gaps_bridged=3, gaps_long=2, invalid_periods=4,
                  stale_events=1, resyncs=1, time_wraps=1, att_rejected=2, numeric_faults=1, output_overruns=3,
                  period_changes=1, period_us=10000, kernel_drops=5, worst_latency_us=480, mean_latency_us=61)
    good = _health(40, 30, 2, rx_bad_crc=8, **fields)
    covered = ({f for f, _ in V.ACCOUNT_KEYS} | {f for _, f in V.FRAME_REJECTS} | {f for f, _ in V.COUNTER_KEYS}
               | {"mean_latency_us"})
    check("every node_health_t field is checked against the exit report (frame account, COUNTER_KEYS or mean)",
          set(V.HEALTH_FIELDS) == covered and len(V.HEALTH_FIELDS) == 38,
          "%d fields, %s" % (len(V.HEALTH_FIELDS), sorted(set(V.HEALTH_FIELDS) ^ covered)))
    report = node_report(good)
    cases = (("closes and matches", good, report, 0, None),
             ("a sample in no class", _health(40, 30, 2, rx_bad_crc=8, **dict(fields, samples_in=1001)),
              report.replace("node.samples_in=1000", "node.samples_in=1001"), 1, None),
             ("resyncs 1 on LCM, 2 in the exit report", good, report.replace("node.resyncs=1", "node.resyncs=2"),
              0, "resyncs 1 != node.resyncs 2"),
             ("period_us missing from the exit report", good, report.replace("node.period_us=10000\n", ""),
              0, "period_us 10000 != node.period_us missing"),
             ("mean latency 61 on LCM, 62.1 in the exit report", good,
              report.replace("node.latency_mean_us=62.0", "node.latency_mean_us=62.1"),
              0, "mean_latency_us 61 != node.latency_mean_us 62.1"))
    for n, (what, h, text, left, diff) in enumerate(cases):
        simdir = os.path.join(workdir, "counters-%d-sim" % n)
        os.makedirs(simdir, exist_ok=True)
        log = V.lcm.EventLog(os.path.join(simdir, "run.lcmlog"), "w", overwrite=True)
        log.write_event(1000, V.CH_TRUTH, _truth(0, 0, (1, 0, 0, 0)).encode())
        log.write_event(2000, V.CH_ATTITUDE, _att(0, 0, (1, 0, 0, 0)).encode())
        log.write_event(3000, V.CH_HEALTH, h.encode())
        log.close()
        with open(os.path.join(simdir, "node.out"), "w") as f:
            f.write(text)
        r = tool("versor-monitor", "--log", os.path.join(simdir, "run.lcmlog"))
        want = want_samples_line(h)
        check("%s: monitor's samples line %s" % (what, "closes" if not left else "ends in UNACCOUNTED %d" % left),
              r.returncode == 0 and samples_lines(r.stdout) == [want] and ("UNACCOUNTED" in want) == bool(left),
              "rc %d: %s, want %s" % (r.returncode, samples_lines(r.stdout), want))
        r = tool("sim-summary", "--dir", simdir, "--check")
        line = [x for x in r.stdout.splitlines() if "samples account closes" in x]
        good_case = not left and diff is None
        check("%s: sim-summary --check's counters check %s" % (what, "passes" if good_case else "fails"),
              verdict(line, good_case) and ("UNACCOUNTED %d" % left in line[0]) == bool(left)
              and (diff in line[0] if diff else "!=" not in line[0]), "%s" % (line or r.stdout[-400:]))


def test_sample_account(workdir):
    print("sim-summary --check: samples sent = ok + invalid + lost (repeats are no samples sent)")
    cases = (("a repeated sample (dup_samples 1)", 2000, dict(samples_ok=2000, dup_samples=1), True),
             ("5 sensor-invalid samples", 100, dict(samples_ok=94, samples_invalid=5, samples_lost=1), True),
             ("a new seq whose time went back (time_backwards 1)", 100,
              dict(samples_ok=98, samples_lost=1, time_backwards=1), True),
             ("a sample unaccounted beside a time_backwards", 100,
              dict(samples_ok=97, samples_lost=1, time_backwards=1), False),
             ("a repeat taken for a sample sent", 100, dict(samples_ok=99, dup_samples=1), False))
    for n, (what, sent, books, good) in enumerate(cases):
        simdir = os.path.join(workdir, "samples-%d-sim" % n)
        os.makedirs(simdir, exist_ok=True)
        write_pairs_log(os.path.join(simdir, "run.lcmlog"), 3)
        write_books(simdir, sent, books)
        r, line = samples_check(simdir)
        check("%s: sim-summary's samples check %s" % (what, "passes" if good else "fails"),
              verdict(line, good), "%s" % (line or r.stdout[-400:]))
    r = tool("sim-summary", "--help")
    text = " ".join(r.stdout.split())
    check("sim-summary --help: frames sent = received + kernel drops; samples sent = ok + invalid + lost",
          r.returncode == 0 and "frames sent = received + kernel drops;" in text
          and "samples sent = ok + invalid + lost," in text and "lost-in-kernel" not in text, text[-900:])


def write_books(simdir, sent, books, first_seq=None):
    """sim.out with sent samples and node.out with the node's sample counters books (the rest 0),
    and node.first_seq when given."""
    with open(os.path.join(simdir, "sim.out"), "w") as f:
        f.write("sim.samples=%d\n" % sent)
    with open(os.path.join(simdir, "node.out"), "w") as f:
        books = dict(dict.fromkeys(("samples_ok", "samples_invalid", "samples_lost", "dup_samples",
                                    "time_backwards"), 0), **books)
        books["samples_in"] = sum(books[k] for k in ("samples_ok", "samples_invalid", "dup_samples",
                                                     "time_backwards"))
        f.write("".join("node.%s=%d\n" % kv for kv in books.items()))
        if first_seq is not None:
            f.write("node.first_seq=%d\n" % first_seq)


T0_US = 5000000   # the sender's timeline in these logs: seq k at T0_US + 1000 k


def on_timeline(ks):
    """Attitude records (seq, sample_time_us) of seqs ks on the sender's timeline."""
    return [(k, T0_US + 1000 * k) for k in ks]


def samples_check(simdir):
    """sim-summary --check on simdir: the run, and its samples-account line(s)."""
    r = tool("sim-summary", "--dir", simdir, "--check")
    return r, [x for x in r.stdout.splitlines() if "samples sent (" in x]


def verdict(line, good):
    """One samples-account line, which passes (good) or fails."""
    return len(line) == 1 and line[0].startswith("  ok   " if good else "  FAIL ")


def write_records_log(path, sent, records):
    """A real log of the truth of seqs 0..sent-1 (on the sender's timeline) and the node's attitude
    records, (seq, sample_time_us) in the node's order."""
    log = V.lcm.EventLog(path, "w", overwrite=True)
    ts = 0
    for ch, m in ([(V.CH_TRUTH, _truth(k, T0_US + 1000 * k, (1, 0, 0, 0))) for k in range(sent)]
                  + [(V.CH_ATTITUDE, _att(k, t, (1, 0, 0, 0))) for k, t in records]):
        ts += 1000
        log.write_event(ts, ch, m.encode())
    log.close()


def test_resync_recount(workdir):
    print("sim-summary --check: a resync onto old samples makes the node count seqs twice; they come off")
    # The real node's records and counters (libversor, both encodings; tests/test_node.c
    # quiet_copies_taken_as_restart has the same shape): seqs 0..39, a 100 ms pause (> stale_us),
    # stray copies of 20..24 (old seq and time: 4 time_backwards, then a resync onto 24, which
    # restarts the books there), the sender resumes at 40..69. Sent 70; ok 71 + lost 15 counts
    # 24..39 twice.
    copies = on_timeline(range(40)) + on_timeline([24]) + on_timeline(range(40, 70))
    # Sample 30's time a bogus 2 s ahead: 31..34 time_backwards with a seq ahead, resync onto 35.
    jump = on_timeline(range(30)) + [(30, T0_US + 30000 + 2000000)] + on_timeline(range(35, 70))
    cases = (("a resync onto copies of old samples (ok 71, lost 15: 16 seqs twice)", copies,
              dict(samples_ok=71, samples_lost=15, time_backwards=4), True),
             ("the same with 5 seqs unaccounted (lost 10)", copies,
              dict(samples_ok=71, samples_lost=10, time_backwards=4), False),
             ("a resync after a bogus time jump ahead (no seq twice)", jump,
              dict(samples_ok=66, time_backwards=4), True))
    for n, (what, records, books, good) in enumerate(cases):
        simdir = os.path.join(workdir, "resync-%d-sim" % n)
        os.makedirs(simdir, exist_ok=True)
        write_records_log(os.path.join(simdir, "run.lcmlog"), 70, records)
        write_books(simdir, 70, books)
        r, line = samples_check(simdir)
        twice = records is copies
        check("%s: sim-summary's samples check %s%s" % (what, "passes" if good else "fails",
                                                        ", naming the 16 seqs counted twice" if twice else ""),
              verdict(line, good)
              and ("- the 16 seqs a resync onto old samples counted twice" in line[0]) == twice,
              "%s" % (line or r.stdout[-400:]))
        if n == 0:
            check("sim-summary's samples line says 16 seqs were counted twice",
                  ", 16 seqs counted twice after a resync onto old samples\n" in r.stdout, r.stdout[:600])


def test_lost_before_first(workdir):
    print("sim-summary: the seqs sent before the first the node received are lost, in no node counter")
    # The real node's records and counters (libversor, both encodings): the sender's first 3 of
    # 70 never reach the node (ok 67, lost 0); the first 16 of 86 never do, then the stream of
    # test_resync_recount 16 seqs on (stray copies of 36..40 after a pause), whose 16 seqs counted
    # twice made ok 71 + lost 15 add up to the 86 sent without the 16 lost at the start.
    cases = (("the first 3 samples lost", 70, on_timeline(range(3, 70)), dict(samples_ok=67), True, 3, 0),
             ("the same with one more unaccounted (ok 66)", 70, on_timeline(range(3, 70)), dict(samples_ok=66), False, 3, 0),
             ("the first 16 lost, and 16 seqs counted twice by a resync onto old samples", 86,
              on_timeline(range(16, 56)) + on_timeline([40]) + on_timeline(range(56, 86)),
              dict(samples_ok=71, samples_lost=15, time_backwards=4), True, 31, 16))
    for n, (what, sent, records, books, good, lost, twice) in enumerate(cases):
        simdir = os.path.join(workdir, "head-%d-sim" % n)
        os.makedirs(simdir, exist_ok=True)
        write_records_log(os.path.join(simdir, "run.lcmlog"), sent, records)
        write_books(simdir, sent, books)
        r, line = samples_check(simdir)
        before = records[0][0]
        check("%s: sim-summary's samples check %s, counting the %d sent before the first seq received"
              % (what, "passes" if good else "fails", before),
              verdict(line, good)
              and " + the %d sent before the first seq the node received" % before in line[0],
              "%s" % (line or r.stdout[-400:]))
        check("%s: sim-summary's samples line says lost %d (%d before the first seq the node received)"
              % (what, lost, before),
              "lost %d (%d before the first seq the node received), " % (lost, before) in r.stdout
              and ("%d seqs counted twice" % twice in r.stdout) == bool(twice), r.stdout[:600])


def test_first_seq_from_node(workdir):
    print("sim-summary: the node's own first seq (node.first_seq) decides the seqs lost before it")
    # the node took seqs 3..69 of 70 (ok 67); the recorder started late and has its records from 10 on
    records = on_timeline(range(10, 70))
    for n, (what, first, good) in enumerate((("node.first_seq 3: the account closes", 3, True),
                                             ("no node.first_seq: the log's first record, 10, over-counts", None, False))):
        simdir = os.path.join(workdir, "first-seq-%d-sim" % n)
        os.makedirs(simdir, exist_ok=True)
        write_records_log(os.path.join(simdir, "run.lcmlog"), 70, records)
        write_books(simdir, 70, dict(samples_ok=67), first_seq=first)
        r, line = samples_check(simdir)
        want = 3 if first is not None else 10
        check("%s: sim-summary's samples check %s" % (what, "passes" if good else "fails"),
              verdict(line, good)
              and " + the %d sent before the first seq the node received" % want in line[0],
              "%s" % (line or r.stdout[-400:]))


def write_pairs_log(path, n):
    """A real log of n truth/attitude pairs (seq 0..n-1); returns the end offset of every event."""
    log = V.lcm.EventLog(path, "w", overwrite=True)
    ends, pos = [], 0
    for s in range(n):
        for ch, m in ((V.CH_TRUTH, _truth(s, s * 10000, (1, 0, 0, 0))),
                      (V.CH_ATTITUDE, _att(s, s * 10000, (1, 0, 0, 0)))):
            data = m.encode()
            log.write_event(1000 * (len(ends) + 1), ch, data)
            pos += 28 + len(ch) + len(data)   # LCM's 28-byte event header, channel, data
            ends.append(pos)
    log.close()
    return ends


def warnings(r):
    return [line for line in r.stderr.splitlines() if "warning" in line]


def test_cut_short(workdir):
    print("logs cut short or damaged: one warning line, the whole events still out")
    whole = os.path.join(workdir, "pairs.lcmlog")
    ends = write_pairs_log(whole, 10)   # 20 events: truth seq k then attitude seq k
    check("the log is 20 events of a 28-byte header, channel and data", os.path.getsize(whole) == ends[-1],
          "%d != %d" % (os.path.getsize(whole), ends[-1]))
    data = open(whole, "rb").read()
    b = ends[15]   # after 16 whole events: 8 pairs; the 17th is a truth record
    cuts = (("exactly at an event boundary", b), ("1 byte into the sync word", b + 1),
            ("3 bytes into the sync word", b + 3), ("inside the header", b + 20),
            ("inside the channel name", b + 28 + 5), ("inside the data", b + 28 + len(V.CH_TRUTH) + 10),
            ("1 byte short of the event's end", ends[16] - 1))
    for what, cut in cuts:
        path = os.path.join(workdir, "cut-%d.lcmlog" % cut)
        with open(path, "wb") as f:
            f.write(data[:cut])
        left = cut - b
        want = ("%s is cut short: the last %s not a whole event (read 16 events)"
                % (path, "byte is" if left == 1 else "%d bytes are" % left)) if left else None
        out = os.path.join(workdir, "cut-%d.csv" % cut)
        r = tool("lcmlog2csv", path, "-o", out)
        rows = list(csv.DictReader(open(out))) if os.path.exists(out) else []
        check("cut %s: lcmlog2csv exits 0 with the 8 whole attitude rows (seq 0-7)" % what,
              r.returncode == 0 and [x["seq"] for x in rows] == [str(s) for s in range(8)],
              "rc %d, %d rows: %s" % (r.returncode, len(rows), r.stderr[-300:]))
        check("cut %s: lcmlog2csv %s" % (what, "warns in one line" if want else "does not warn"),
              warnings(r) == (["lcmlog2csv: warning: " + want] if want else []), r.stderr.strip())
        if want:
            check("cut %s: lcmlog2csv's summary says the log is cut short" % what,
                  "8 attitude rows, 8 joined with truth (100.0%), 0 with imu (from a log cut short)" in r.stderr,
                  r.stderr.strip())
        r = tool("versor-monitor", "--log", path)
        m = re.search(r"messages      : attitude (\d+) @ [0-9.]+ Hz\s+truth (\d+)", r.stdout)
        check("cut %s: monitor --log exits 0 and shows the 8 whole pairs" % what,
              r.returncode == 0 and m is not None and m.groups() == ("8", "8"),
              "rc %d: %s" % (r.returncode, (m.group(0) if m else r.stdout[-300:])))
        check("cut %s: monitor %s" % (what, "warns in one line, on stderr and on its log line" if want
                                      else "does not warn"),
              r.stderr.strip().splitlines() == (["versor-monitor: warning: " + want] if want else [])
              and r.stdout.startswith("log           : %s\n" % (want or path)),
              r.stderr.strip() + " | " + (r.stdout.splitlines() or [""])[0])

    # the other tools on one cut inside the data and on the boundary
    for what, cut in (cuts[5], cuts[0]):
        path = os.path.join(workdir, "cut-%d.lcmlog" % cut)
        want = ("%s is cut short: the last %d bytes are not a whole event (read 16 events)"
                % (path, cut - b)) if cut > b else None
        chdir = os.path.join(workdir, "cut-%d-channels" % cut)
        r = tool("lcmlog2csv", path, "--channels", chdir)
        att_csv = os.path.join(chdir, V.CH_ATTITUDE + ".csv")
        one = "one warning" if want else "no warning"
        check("cut %s: lcmlog2csv --channels exits 0, 8 attitude rows, %s" % (what, one),
              r.returncode == 0 and os.path.exists(att_csv) and sum(1 for _ in open(att_csv)) == 9
              and warnings(r) == (["lcmlog2csv: warning: " + want] if want else [])
              and ("(from a log cut short)" in r.stderr) == bool(want), r.stderr.strip())
        png = os.path.join(workdir, "cut-%d.png" % cut)
        r = tool("plot-run", path, "-o", png, timeout=120)
        check("cut %s: plot-run exits 0, draws the PNG, %s" % (what, one),
              r.returncode == 0 and png_size(png) is not None
              and warnings(r) == (["plot-run: warning: " + want] if want else []), r.stderr.strip()[-300:])
        simdir = os.path.join(workdir, "cut-%d-sim" % cut)
        os.makedirs(simdir, exist_ok=True)
        run_log = os.path.join(simdir, "run.lcmlog")
        with open(run_log, "wb") as f:
            f.write(data[:cut])
        want_sim = want.replace(path, run_log) if want else None
        r = tool("sim-summary", "--dir", simdir)
        txt = os.path.join(simdir, "summary.txt")
        summary = open(txt).read() if os.path.exists(txt) else ""
        check("cut %s: sim-summary exits 0, counts 8 attitude, %s" % (
              what, "warns, says it in summary.txt" if want else "no warning, no log line"),
              r.returncode == 0 and "8 attitude, 8 truth" in summary
              and r.stderr.strip().splitlines() == (["sim-summary: warning: " + want_sim] if want else [])
              and (("  log:        %s\n" % want_sim) in summary if want else "  log:" not in summary),
              "rc %d: %s | %s" % (r.returncode, r.stderr.strip(), summary[-300:]))
        # (no sim.out / node.out here: other checks fail too, so only this check's line tells)
        r = tool("sim-summary", "--dir", simdir, "--check")
        line = ("  FAIL run.lcmlog is whole, every byte in a whole event (it is cut short)" if want
                else "  ok   run.lcmlog is whole, every byte in a whole event")
        check("cut %s: sim-summary --check %s 'run.lcmlog is whole'" % (what, "fails" if want else "passes"),
              r.returncode == 1 and line + "\n" in r.stdout, r.stdout[-400:])

    # damage in the middle: LCM's EventLog stops there; the tools skip to the next sync word
    cases = (("9 bytes of garbage after the 6th event", data[:ends[5]] + b"garbage!!" + data[ends[5]:],
              "is damaged: skipped 9 bytes between events (1 place), not part of any event (read 20 events)", 10, 10),
             ("half an event in the middle, zeros at the end",
              data[:ends[5]] + data[ends[5]:ends[5] + 16] + data[ends[6]:] + bytes(50),
              "is cut short: the last 50 bytes are not a whole event, and skipped 16 bytes between events "
              "(1 place), not part of any event (read 19 events)", 10, 9))
    for n, (what, content, want, n_att, n_truth) in enumerate(cases):
        path = os.path.join(workdir, "damaged-%d.lcmlog" % n)
        with open(path, "wb") as f:
            f.write(content)
        out = os.path.join(workdir, "damaged-%d.csv" % n)
        r = tool("lcmlog2csv", path, "-o", out)
        rows = list(csv.DictReader(open(out))) if os.path.exists(out) else []
        check("%s: lcmlog2csv exits 0 with all %d attitude rows, one warning" % (what, n_att),
              r.returncode == 0 and len(rows) == n_att
              and warnings(r) == ["lcmlog2csv: warning: %s %s" % (path, want)],
              "rc %d, %d rows: %s" % (r.returncode, len(rows), r.stderr.strip()))
        r = tool("versor-monitor", "--log", path)
        m = re.search(r"messages      : attitude (\d+) @ [0-9.]+ Hz\s+truth (\d+)", r.stdout)
        check("%s: monitor shows attitude %d, truth %d, one warning" % (what, n_att, n_truth),
              r.returncode == 0 and m is not None and m.groups() == (str(n_att), str(n_truth))
              and r.stderr.strip().splitlines() == ["versor-monitor: warning: %s %s" % (path, want)],
              r.stderr.strip() + " | " + (m.group(0) if m else r.stdout[-300:]))

    # a channel name that is not UTF-8 (LCM's EventLog raises UnicodeDecodeError on it)
    path = os.path.join(workdir, "bad-channel.lcmlog")
    bad = bytearray(data)
    bad[ends[3] + 28] = 0xFF   # the first byte of the 5th event's channel name
    with open(path, "wb") as f:
        f.write(bytes(bad))
    r = tool("versor-monitor", "--log", path)
    check("a channel name that is not UTF-8: monitor counts it as a foreign channel, no traceback",
          r.returncode == 0 and "Traceback" not in r.stderr and "undecodable 0" in r.stdout
          and "other         : \\xffERSOR_TRUTH=1" in r.stdout and not warnings(r),
          r.stderr[-300:] + r.stdout[-300:])


def start_xvfb(xvfb, errlog):
    """Starts Xvfb on a free display (not 0: other sessions may use the low ones);
    returns (process, ":N") once a client can connect, or (None, None)."""
    base = 100 + os.getpid() % 400
    for n in range(base, base + 10):
        if os.path.exists("/tmp/.X%d-lock" % n) or os.path.exists("/tmp/.X11-unix/X%d" % n):
            continue
        xs = subprocess.Popen([xvfb, ":%d" % n, "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                              stdout=subprocess.DEVNULL, stderr=errlog)
        env = dict(os.environ, DISPLAY=":%d" % n)
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and xs.poll() is None:
            if subprocess.run(["xwininfo", "-root"], capture_output=True, env=env).returncode == 0:
                return xs, ":%d" % n
            time.sleep(0.2)
        if xs.poll() is None:
            xs.kill()
        xs.wait()
    return None, None


def test_lcm_spy(tel_publish, workdir):
    print("lcm-spy")
    r = tool("lcm-spy", "--build-jar", timeout=180)
    jar = r.stdout.strip()
    names = zipfile.ZipFile(jar).namelist() if r.returncode == 0 and os.path.exists(jar) else []
    check("types jar builds with versor/*.class",
          all("versor/%s.class" % t in names for t in
              ("attitude_t", "truth_t", "imu_sample_t", "node_health_t", "sim_status_t")), r.stderr.strip())
    cp = tool("lcm-spy", "--print-classpath").stdout.strip()
    r = subprocess.run(["java", "-Djava.awt.headless=true", "-cp", cp, "lcm.spy.Spy"],
                       capture_output=True, text=True, timeout=60)
    check("headless lcm.spy.Spy loads the 5 versor types", "Found 5 LCM types" in r.stdout,
          r.stdout[-300:] + r.stderr[-300:])
    xvfb = "/usr/bin/Xvfb"
    if not os.path.exists(xvfb):
        print("  (Xvfb not installed: lcm-spy's window is not tested)")
        return
    xerr = open(os.path.join(workdir, "xvfb.log"), "w")
    xs, disp = start_xvfb(xvfb, xerr)
    spy = None
    try:
        if not check("Xvfb starts", xs is not None, "see %s" % xerr.name):
            return
        env = dict(os.environ, DISPLAY=disp)
        spy_log = open(os.path.join(workdir, "lcm-spy.log"), "w+")
        spy = subprocess.Popen([PY, os.path.join(TOOLS, "lcm-spy")], stdout=spy_log, stderr=subprocess.STDOUT,
                               env=env, cwd=ROOT)
        title = False
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not title and spy.poll() is None:
            time.sleep(0.5)
            w = subprocess.run(["xwininfo", "-root", "-tree"], capture_output=True, text=True, env=env)
            title = '"LCM Spy"' in w.stdout
        spy_log.seek(0)
        check("lcm-spy opens its window under Xvfb", title, spy_log.read()[-400:])
        pub = subprocess.run([tel_publish, "50", "5"], capture_output=True, text=True, timeout=30)
        time.sleep(1.0)
        alive = spy.poll() is None
        spy_log.seek(0)
        text = spy_log.read()
        check("lcm-spy survives live versor traffic", alive and pub.returncode == 0
              and "Exception" not in text and "Found 5 LCM types" in text, text[-400:])
    finally:
        if spy is not None and spy.poll() is None:
            spy.terminate()
            spy.wait(timeout=10)
        if xs is not None:
            xs.terminate()
            xs.wait(timeout=10)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tel-publish", required=True, help="the built tools/tests/tel_publish.c")
    ap.add_argument("--lcm-logger", required=True)
    ap.add_argument("--lcm-logplayer", required=True)
    ap.add_argument("--log", required=True, help="committed recorded log to check")
    ap.add_argument("--workdir", required=True)
    args = ap.parse_args()
    if not os.environ.get("VERSOR_TEST_NETNS"):
        os.environ["VERSOR_TEST_NETNS"] = "1"
        os.execv(os.path.join(HERE, "netns.sh"), [os.path.join(HERE, "netns.sh"), PY] + sys.argv)
    os.makedirs(args.workdir, exist_ok=True)
    tel = os.path.abspath(args.tel_publish)
    test_helpers()
    test_telemetry_roundtrip(tel)
    test_monitor_live(tel)
    fresh = make_fresh_log(args.workdir, args.lcm_logger)
    if os.path.exists(fresh):
        test_log(fresh, args.workdir, "fresh")
    test_log(os.path.abspath(args.log), args.workdir, "committed")
    test_replay(os.path.abspath(args.log), args.lcm_logplayer)
    test_failures(args.workdir)
    test_hostile(args.workdir)
    test_restart_joins(args.workdir)
    test_yaw_wrap(args.workdir)
    test_monitor_join(args.workdir)
    test_frame_account(args.workdir)
    test_health_counters(args.workdir)
    test_sample_account(args.workdir)
    test_resync_recount(args.workdir)
    test_lost_before_first(args.workdir)
    test_first_seq_from_node(args.workdir)
    test_cut_short(args.workdir)
    test_lcm_spy(tel, args.workdir)
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
