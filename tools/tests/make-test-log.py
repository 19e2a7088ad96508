#!/usr/bin/env python3
"""make-test-log.py: records a small synthetic versor run with LCM's lcm-logger.

Publishes, through real LCM, about 2 s of a run at 100 Hz while a real
`lcm-logger` records the bus, then stops the logger (SIGINT) and checks the
file. Run it inside a private network namespace (tools/tests/netns.sh) so the
traffic stays there:

    tools/tests/netns.sh .venv/bin/python tools/tests/make-test-log.py \
        --lcm-logger .venv/lcm-prefix/bin/lcm-logger -o tests/data/tools-test.lcmlog

What it publishes for sample k = 0..N-1 (seq = 1000 + k, sample_time_us =
5 000 000 + 10 000 k):
  VERSOR_TRUTH     q_true(t) = Rz(yaw) Ry(pitch) Rx(roll), roll = 20 deg sin(2 pi 0.5 t),
                   pitch = 10 deg sin(2 pi 0.3 t), yaw = 170 deg + 40 deg/s t (crosses
                   +-180 deg at t = 0.25 s), omega_b from the exact derivative. Not published for
                   every 25th sample (k % 25 == 24): those attitudes have no truth.
  VERSOR_ATTITUDE  q_est = q_true (x) d, d = rotation of PERTURB_RAD about the fixed body
                   axis AXIS, so conj(q_true) q_est = d and the error angle is PERTURB_RAD;
                   every 7th sample is sent as -q_est (same rotation). status DEGRADED for
                   k in [100, 110), else VALID.
  VERSOR_IMU       gyro = omega_b, accel = gravity in body, mag every 4th sample.
  VERSOR_HEALTH    at 2 Hz and at the end, counters growing with the samples; its
                   frame account closes (received = used + pending + rejected).
  VERSOR_SIM       at 2 Hz, done = 1 in the last one; scenario SCENARIO names the
                   perturbation so tests can check it.
"""

import argparse
import math
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import versor_lcm as V  # noqa: E402

PERTURB_RAD = 0.01
AXIS = (0.6, 0.0, 0.8)
SCENARIO = "tools-test-synthetic perturb_rad=0.01"
RATE_HZ = 100.0
SEQ0 = 1000
T0_US = 5_000_000
GRAVITY = 9.80665


def axis_angle(axis, angle):
    s = math.sin(0.5 * angle)
    return (math.cos(0.5 * angle), s * axis[0], s * axis[1], s * axis[2])


def q_true_at(t):
    """Truth trajectory: Euler ZYX angles (rad) and their rates at time t (s)."""
    roll = math.radians(20.0) * math.sin(2 * math.pi * 0.5 * t)
    pitch = math.radians(10.0) * math.sin(2 * math.pi * 0.3 * t)
    yaw = math.radians(170.0) + math.radians(40.0) * t
    droll = math.radians(20.0) * 2 * math.pi * 0.5 * math.cos(2 * math.pi * 0.5 * t)
    dpitch = math.radians(10.0) * 2 * math.pi * 0.3 * math.cos(2 * math.pi * 0.3 * t)
    dyaw = math.radians(40.0)
    qz = axis_angle((0, 0, 1), yaw)
    qy = axis_angle((0, 1, 0), pitch)
    qx = axis_angle((1, 0, 0), roll)
    q = V.qmul(V.qmul(qz, qy), qx)
    # omega_b for ZYX Euler angles (Titterton & Weston 3.52, inverted).
    p = droll - math.sin(pitch) * dyaw
    qr = math.cos(roll) * dpitch + math.sin(roll) * math.cos(pitch) * dyaw
    r = -math.sin(roll) * dpitch + math.cos(roll) * math.cos(pitch) * dyaw
    return q, (p, qr, r)


def rotate_inv(q, v):
    """v_b = conj(q) v_n q for q = q_nb."""
    p = V.qmul(V.qmul(V.qconj(q), (0.0,) + tuple(v)), q)
    return p[1:]


def health(k):
    """Counters after k samples; the frame account closes: received = used + pending + rejects."""
    h = V.versor.node_health_t()
    h.utime = int(time.time() * 1e6)
    h.frames_used = 3 * k + k // 4            # TIME, GYRO, ACCEL per sample, MAG every 4th
    h.frames_pending = 2 if k % 100 == 50 else 0   # a gauge: a sample half in at k = 50, 150
    h.rx_bad_crc = k // 60
    h.rx_unknown_id = k // 100
    h.rx_duplicate = k // 90
    h.rx_incomplete = k // 150                 # samples given up ...
    h.rx_incomplete_frames = 2 * (k // 150)    # ... with the 2 frames each that came
    h.frames_received = (h.frames_used + h.frames_pending + h.rx_bad_crc + h.rx_unknown_id
                         + h.rx_duplicate + h.rx_incomplete_frames)
    h.samples_in = h.samples_ok = k            # the samples account closes: every sample taken
    h.period_us = round(1e6 / RATE_HZ) if k >= 9 else 0   # a gauge: learned from the first 8 intervals
    h.rx_counter_jump = 1 if k > 120 else 0
    h.rx_counter_skipped = 2 if k > 120 else 0   # the jump skipped the 2 counters of the lost samples
    h.samples_lost = 2 if k > 120 else 0
    h.gaps_bridged = 1 if k > 120 else 0
    h.worst_latency_us = 180 + k // 10
    h.mean_latency_us = 45
    return h


def sim(k, n, t, done):
    s = V.versor.sim_status_t()
    s.utime = int(time.time() * 1e6)
    s.scenario = SCENARIO
    s.sim_time = t
    hk = health(k)
    s.frames_sent = hk.frames_received        # every frame sent was received (no kernel drops)
    s.samples_sent = k
    s.faults_injected = hk.rx_bad_crc + hk.rx_unknown_id + hk.rx_duplicate + hk.rx_incomplete
    s.done = 1 if done else 0
    return s


def recorded_done(path):
    """True when the (growing) log holds the final VERSOR_SIM message (done = 1)."""
    try:
        for _, ch, msg in V.read_log(path):
            if ch == V.CH_SIM and msg is not None and msg.done:
                return True
    except (IOError, ValueError, RuntimeError):
        pass
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    ap.add_argument("-o", "--output", required=True, help="log file to write (overwritten)")
    ap.add_argument("--lcm-logger", default=os.path.join(V.VENV, "lcm-prefix", "bin", "lcm-logger"))
    ap.add_argument("--samples", type=int, default=200, help="samples to publish (default 200 = 2 s)")
    args = ap.parse_args()

    lc = V.lcm.LCM()
    tmp = args.output + ".part"
    if os.path.exists(tmp):
        os.remove(tmp)
    logger = subprocess.Popen([args.lcm_logger, "-q", "-f", "--flush-interval=20", "-c", "VERSOR_.*", tmp])
    try:
        # Wait until the logger records: warm-up sim status (sim_time 0, done 0).
        deadline = time.monotonic() + 10.0
        while not (os.path.exists(tmp) and os.path.getsize(tmp) > 0):
            if time.monotonic() > deadline or logger.poll() is not None:
                sys.exit("make-test-log: lcm-logger did not start recording")
            lc.publish(V.CH_SIM, sim(0, args.samples, 0.0, False).encode())
            time.sleep(0.05)
        d = axis_angle(AXIS, PERTURB_RAD)
        period = 1.0 / RATE_HZ
        start = time.monotonic()
        n = args.samples
        for k in range(n):
            t = k * period
            seq = SEQ0 + k
            ts = T0_US + int(round(k * 1e6 * period))
            q_t, omega = q_true_at(t)
            if k % 25 != 24:
                tr = V.versor.truth_t()
                tr.utime = int(time.time() * 1e6)
                tr.sample_time_us, tr.seq, tr.q, tr.omega = ts, seq, list(q_t), list(omega)
                lc.publish(V.CH_TRUTH, tr.encode())
            im = V.versor.imu_sample_t()
            im.utime = int(time.time() * 1e6)
            im.sample_time_us, im.seq = ts, seq
            im.gyro = list(omega)
            im.accel = list(rotate_inv(q_t, (0.0, 0.0, -GRAVITY)))
            if k % 4 == 0:
                im.mag = list(rotate_inv(q_t, (20.0, 0.0, 45.0)))
                im.has_mag = 1
            im.flags = 0
            lc.publish(V.CH_IMU, im.encode())
            q_e = V.qmul(q_t, d)
            if k % 7 == 3:
                q_e = tuple(-c for c in q_e)
            at = V.versor.attitude_t()
            at.utime = int(time.time() * 1e6)
            at.sample_time_us, at.seq = ts, seq
            at.q = list(q_e)
            at.rate = list(omega)
            at.status = V.versor.attitude_t.STATUS_DEGRADED if 100 <= k < 110 else V.versor.attitude_t.STATUS_VALID
            lc.publish(V.CH_ATTITUDE, at.encode())
            if k % 50 == 49:
                lc.publish(V.CH_HEALTH, health(k + 1).encode())
                lc.publish(V.CH_SIM, sim(k + 1, n, t + period, False).encode())
            delay = start + (k + 1) * period - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        lc.publish(V.CH_HEALTH, health(n).encode())
        lc.publish(V.CH_SIM, sim(n, n, n * period, True).encode())
        # Stop the logger only once it has written the last message (it drops
        # what is still in its socket when interrupted).
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and not recorded_done(tmp):
            time.sleep(0.05)
    finally:
        logger.send_signal(signal.SIGINT)
        try:
            logger.wait(timeout=10)
        except subprocess.TimeoutExpired:
            logger.kill()
            logger.wait()
    counts = {}
    for _, ch, msg in V.read_log(tmp):
        if msg is not None:
            counts[ch] = counts.get(ch, 0) + 1
    os.replace(tmp, args.output)
    print("make-test-log: %s, %d bytes: %s" % (args.output, os.path.getsize(args.output),
                                               ", ".join("%s %d" % kv for kv in sorted(counts.items()))))
    seqs = {msg.seq for _, ch, msg in V.read_log(args.output) if ch == V.CH_ATTITUDE and msg is not None}
    missing = sorted(set(range(SEQ0, SEQ0 + n)) - seqs)
    if missing:
        sys.exit("make-test-log: the log lacks %d of the %d attitude messages published (seq %s)"
                 % (len(missing), n, ", ".join(map(str, missing[:20]))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
