"""Shared helpers of the versor LCM tools (versor-monitor, lcmlog2csv, plot-run).

- makes the tools run inside the project venv (.venv) and find the Python
  types that lcm-gen generated from tools/lcmtypes/ (build/lcmgen/python);
- maps the channels of docs/lcm.md to their types and decodes
  messages from the bus or from an LCM log (read_log: LCM's event-log format,
  read here so that a log cut short or damaged is counted, see LogReport);
- quaternion helpers for q_nb (w, x, y, z, Hamilton, body -> NED): Euler
  angles in the aerospace ZYX convention (q = Rz(yaw) Ry(pitch) Rx(roll)) and
  the attitude error angle 2 atan2(|e_v|, |e_w|) of e = conj(q_true) q_est;
- SampleIndex: truth or IMU records joined to an attitude by
  seq and sample_time_us;
- RunState: everything a monitor shows (latest records, error against truth
  joined by seq and sample_time_us, node health, message rates).
"""

import math
import os
import shutil
import struct
import subprocess
import sys
from collections import OrderedDict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, ".venv")


def _ensure_venv():
    """Re-executes the running tool with .venv/bin/python when started elsewhere."""
    vpy = os.path.join(VENV, "bin", "python")
    if os.path.realpath(sys.prefix) == os.path.realpath(VENV):
        return
    if os.environ.get("VERSOR_IN_VENV"):
        return
    if not os.path.exists(vpy):
        sys.stderr.write("versor: %s is missing; run `make deps` in %s\n" % (vpy, ROOT))
        sys.exit(2)
    os.environ["VERSOR_IN_VENV"] = "1"
    os.execv(vpy, [vpy, os.path.abspath(sys.argv[0])] + sys.argv[1:])


_ensure_venv()

LCMGEN_PY = os.environ.get("VERSOR_LCMGEN_PY", os.path.join(ROOT, "build", "lcmgen", "python"))
LCMTYPES_DIR = os.path.join(ROOT, "tools", "lcmtypes")


def _ensure_types():
    """Generates the Python types when missing or older than a .lcm file: the same
    lcm-gen call as mk/lcm.mk's rule, so the tools work without a make run."""
    stamp = os.path.join(LCMGEN_PY, "versor", ".stamp")
    types = sorted(os.path.join(LCMTYPES_DIR, f) for f in os.listdir(LCMTYPES_DIR) if f.endswith(".lcm"))
    newest = max((os.path.getmtime(f) for f in types), default=0.0)
    if "VERSOR_LCMGEN_PY" not in os.environ and (
            not os.path.exists(stamp) or os.path.getmtime(stamp) < newest):
        gen = os.path.join(VENV, "lcm-prefix", "bin", "lcm-gen")
        sys.stderr.write("versor: generating the LCM Python types into %s\n" % LCMGEN_PY)
        shutil.rmtree(os.path.join(LCMGEN_PY, "versor"), ignore_errors=True)
        os.makedirs(LCMGEN_PY, exist_ok=True)
        subprocess.run([gen, "-p", "--ppath", LCMGEN_PY] + types, check=True)
        open(stamp, "w").close()
    if LCMGEN_PY not in sys.path:
        sys.path.insert(0, LCMGEN_PY)


_ensure_types()

import lcm  # noqa: E402  (after the venv / path set-up above)
import versor  # noqa: E402  generated package

CH_ATTITUDE = "VERSOR_ATTITUDE"
CH_TRUTH = "VERSOR_TRUTH"
CH_IMU = "VERSOR_IMU"
CH_HEALTH = "VERSOR_HEALTH"
CH_SIM = "VERSOR_SIM"

CHANNEL_TYPES = {
    CH_ATTITUDE: versor.attitude_t,
    CH_TRUTH: versor.truth_t,
    CH_IMU: versor.imu_sample_t,
    CH_HEALTH: versor.node_health_t,
    CH_SIM: versor.sim_status_t,
}
CHANNELS = list(CHANNEL_TYPES)

STATUS_NAMES = {
    versor.attitude_t.STATUS_VALID: "valid",
    versor.attitude_t.STATUS_DEGRADED: "degraded",
    versor.attitude_t.STATUS_INVALID: "invalid",
}

# node_health_t counters in declaration order (everything but utime).
HEALTH_FIELDS = [f for f in versor.node_health_t.__slots__ if f != "utime"]

# The frame reject classes of node_health_t (docs/lcm.md) and their short names:
# frames_received = frames_used + frames_pending + the sum of these.
FRAME_REJECTS = (("crc", "rx_bad_crc"), ("length", "rx_bad_length"), ("id", "rx_unknown_id"),
                 ("format", "rx_wrong_format"), ("error", "rx_error_frames"),
                 ("remote", "rx_remote_frames"), ("counter", "rx_bad_counter"),
                 ("duplicate", "rx_duplicate"), ("incomplete", "rx_incomplete_frames"))


def frame_account(h):
    """(rejected, unaccounted) of a node_health_t: unaccounted = received - used - pending - rejected."""
    rejected = sum(getattr(h, f) for _, f in FRAME_REJECTS)
    return rejected, h.frames_received - h.frames_used - h.frames_pending - rejected


def frames_line(h):
    """The frame account of a node_health_t on one line; it ends in UNACCOUNTED n unless it closes."""
    rejected, left = frame_account(h)
    return ("frames        : received %d = used %d + pending %d + rejected %d (%s)%s"
            % (h.frames_received, h.frames_used, h.frames_pending, rejected,
               ", ".join("%s %d" % (k, getattr(h, f)) for k, f in FRAME_REJECTS),
               "  UNACCOUNTED %d" % left if left else ""))


# The samples account of node_health_t (node.h): every sample the node took in is in
# exactly one of these. samples_in = samples_ok + samples_duplicate + rx_time_backwards + samples_invalid.
SAMPLE_CLASSES = (("ok", "samples_ok"), ("duplicate", "samples_duplicate"),
                  ("time backwards", "rx_time_backwards"), ("invalid", "samples_invalid"))


def samples_left(h):
    """samples_in minus the samples of its four classes: 0 when the samples account closes."""
    return h.samples_in - sum(getattr(h, f) for _, f in SAMPLE_CLASSES)


def _samples_sum(h):
    """'in N = ok N + duplicate N + time backwards N + invalid N' of a node_health_t."""
    return "in %d = %s" % (h.samples_in, " + ".join("%s %d" % (k, getattr(h, f)) for k, f in SAMPLE_CLASSES))


def samples_line(h):
    """The samples account of a node_health_t on one line; it ends in UNACCOUNTED n unless it closes."""
    left = samples_left(h)
    return "samples       : %s%s" % (_samples_sum(h), "  UNACCOUNTED %d" % left if left else "")


def _report_int(report, key):
    """An integer line of a key=value exit report; None when missing or not a number."""
    try:
        return int(float(report[key]))
    except (KeyError, ValueError):
        return None


# node_health_t frame fields and the node's exit report lines they must equal.
ACCOUNT_KEYS = (("frames_received", "node.socket_frames"), ("frames_received", "node.frames_rx"),
                ("frames_used", "node.frames_used"), ("frames_pending", "node.frames_pending"),
                ("rx_bad_crc", "node.bad_crc"), ("rx_bad_length", "node.bad_len"),
                ("rx_unknown_id", "node.unknown_id"), ("rx_wrong_format", "node.wrong_format"),
                ("rx_error_frames", "node.err_frames"), ("rx_remote_frames", "node.rtr_frames"),
                ("rx_bad_counter", "node.bad_counter"), ("rx_duplicate", "node.duplicates"),
                ("rx_incomplete_frames", "node.incomplete_frames"))


def _report_differs(pairs, node):
    """'field v != key line' for each (field, v, key) whose exit report line is not v (a missing line differs)."""
    return ["%s %d != %s %s" % (f, v, k, node.get(k, "missing")) for f, v, k in pairs if v != _report_int(node, k)]


def _account_check(what, left, diff):
    """(ok, line) of an account check: it closes (left 0) and nothing differs from the exit report."""
    if left:
        what += " (UNACCOUNTED %d)" % left
    if diff:
        what += " (%s)" % ", ".join(diff)
    return left == 0 and not diff, what


def health_account(h, node):
    """(ok, line) of the check: the frame account of the VERSOR_HEALTH message h closes and
    every field of it equals the node's exit report (node.*; a missing line differs)."""
    rejected, left = frame_account(h)
    pairs = [(f, getattr(h, f), k) for f, k in ACCOUNT_KEYS] + [("rejected", rejected, "node.frames_rejected")]
    return _account_check("the last VERSOR_HEALTH's frame account closes and matches the node's exit report: "
                          "received %d = used %d + pending %d + rejected %d"
                          % (h.frames_received, h.frames_used, h.frames_pending, rejected),
                          left, _report_differs(pairs, node))


# The other node_health_t fields and the node's exit report lines they must equal
# (mean_latency_us: the line has one decimal, the field is truncated).
COUNTER_KEYS = (("rx_incomplete", "node.incomplete_samples"), ("rx_counter_jump", "node.counter_jumps"),
                ("rx_counter_skipped", "node.counter_skipped"), ("rx_mag_late", "node.mag_late"),
                ("rx_queue_overruns", "node.queue_overruns"), ("rx_time_backwards", "node.time_backwards"),
                ("samples_in", "node.samples_in"), ("samples_ok", "node.samples_ok"),
                ("samples_duplicate", "node.dup_samples"), ("samples_invalid", "node.samples_invalid"),
                ("samples_clipped", "node.samples_clipped"), ("samples_lost", "node.samples_lost"),
                ("gaps_bridged", "node.gaps_bridged"), ("gaps_long", "node.gaps_long"),
                ("invalid_periods", "node.invalid_periods"), ("stale_events", "node.stale_events"),
                ("resyncs", "node.resyncs"), ("time_wraps", "node.time_wraps"),
                ("att_rejected", "node.att_rejected"), ("numeric_faults", "node.numeric_faults"),
                ("output_overruns", "node.output_overruns"), ("period_changes", "node.period_changes"),
                ("period_us", "node.period_us"), ("kernel_drops", "node.kernel_drops"),
                ("worst_latency_us", "node.latency_worst_us"))


def health_counters(h, node):
    """(ok, line) of the check: the samples account of the VERSOR_HEALTH message h closes and
    every field of it but the frame account's (health_account) equals the node's exit report."""
    diff = _report_differs([(f, getattr(h, f), k) for f, k in COUNTER_KEYS], node)
    try:
        mean = float(node["node.latency_mean_us"])
    except (KeyError, ValueError):
        mean = None
    if mean is None or not h.mean_latency_us - 0.05 <= mean < h.mean_latency_us + 1.05:
        diff.append("mean_latency_us %d != node.latency_mean_us %s"
                    % (h.mean_latency_us, node.get("node.latency_mean_us", "missing")))
    return _account_check("the last VERSOR_HEALTH's samples account closes and its %d other counters match the "
                          "node's exit report: %s" % (len(COUNTER_KEYS) + 1, _samples_sum(h)),
                          samples_left(h), diff)


def recorded_health_checks(path, node):
    """The checks of a node run's LCM recording at path against its exit report node, as
    (ok, what) pairs: the log is readable and whole, it has a VERSOR_HEALTH, and the last one
    passes health_account and health_counters. Returns (checks, the decoded VERSOR_HEALTH
    messages)."""
    rep, health, checks = LogReport(), [], []
    try:
        health = [m for _, ch, m in read_log(path, rep) if ch == CH_HEALTH and m is not None]
    except Exception as e:   # a missing or unreadable log is a failure, not a traceback
        checks.append((False, "the LCM recording is readable (%s)" % e))
    checks.append((rep.problem() is None, "the LCM recording is whole (%s)" % rep.problem()))
    if not health:
        checks.append((False, "VERSOR_HEALTH was recorded"))
    else:
        checks += [health_account(health[-1], node), health_counters(health[-1], node)]
    return checks, health


LOG_SYNC = b"\xed\xa1\xda\x01"


def decode(channel, data):
    """Decodes one message of a versor channel; None for other channels or bad data."""
    typ = CHANNEL_TYPES.get(channel)
    if typ is None:
        return None
    try:
        return typ.decode(data)
    except (ValueError, struct.error):   # wrong fingerprint, or a payload cut short
        return None


class LogError(Exception):
    """An input the tools cannot read: missing, not a file, not an LCM log."""


def check_log(path):
    """Raises LogError unless path is a readable LCM event log."""
    if not os.path.exists(path):
        raise LogError("%s: no such file" % path)
    if not os.path.isfile(path):
        raise LogError("%s: not a file" % path)
    if not is_lcm_log(path):
        raise LogError("%s: not an LCM event log (it does not start with LCM's sync word)" % path)


def run_main(main, tool):
    """Runs a tool's main(): an unreadable input ends it with one line and exit status 2."""
    try:
        return main()
    except (LogError, OSError) as e:
        sys.stderr.write("%s: %s\n" % (tool, e))
        return 2


# An event: sync word, event number, timestamp (us), channel length, data length
# (big-endian), then the channel name and the data.
EVENT_HEADER = struct.Struct(">Iqqii")
EVENT_SYNC = struct.unpack(">I", LOG_SYNC)[0]
MAX_CHANNEL_LEN = 1000   # LCM's reader refuses a channel length outside 1..999


def _count(n, word):
    return "%d %s%s" % (n, word, "" if n == 1 else "s")


class LogReport:
    """What reading a log found besides its whole events; complete once the log was read to its end."""

    def __init__(self):
        self.path = None
        self.events = 0     # whole events read
        self.trailing = 0   # bytes after the last whole event: the log is cut short
        self.skipped = 0    # bytes between whole events that are no event, skipped up to the next sync word
        self.gaps = 0       # places where bytes were skipped

    def problem(self):
        """What is wrong with the log in one sentence, or None when it is whole."""
        parts = []
        if self.trailing:
            parts.append("is cut short: the last %s not a whole event"
                         % ("byte is" if self.trailing == 1 else "%d bytes are" % self.trailing))
        if self.skipped:
            parts.append("%s skipped %s between events (%s), not part of any event"
                         % ("and" if parts else "is damaged:", _count(self.skipped, "byte"),
                            _count(self.gaps, "place")))
        if not parts:
            return None
        return "%s %s (read %s)" % (self.path, ", ".join(parts), _count(self.events, "event"))

    def damage(self):
        """"cut short", "damaged", "cut short and damaged", or None when the log is whole."""
        return " and ".join(k for k, n in (("cut short", self.trailing), ("damaged", self.skipped)) if n) or None

    def warn(self, tool):
        """Prints the one warning line when the log is not whole; True when it printed."""
        p = self.problem()
        if p:
            sys.stderr.write("%s: warning: %s\n" % (tool, p))
        return p is not None


def _next_sync(f, start):
    """Offset of the next sync word at or after start; None when there is none."""
    f.seek(start)
    base, buf = start, b""
    while True:
        chunk = f.read(1 << 16)
        if not chunk:
            return None
        buf += chunk
        i = buf.find(LOG_SYNC)
        if i >= 0:
            return base + i
        keep = min(3, len(buf))   # a sync word may straddle two chunks
        base += len(buf) - keep
        buf = buf[len(buf) - keep:]


def read_events(path, report=None):
    """Yields (log_timestamp_us, channel, data) for every whole event of an LCM log, in order.

    LCM's lcm.EventLog is not used for reading: it ends silently at an event
    cut short, and it drops a whole event that garbage follows and everything
    after that garbage. Here bytes that are not a whole event are skipped up to
    the next sync word (as LCM resyncs) and counted in report (a LogReport)."""
    check_log(path)
    rep = report if report is not None else LogReport()
    rep.path = path
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size   # a log still being written is read up to here
        pos = end = 0   # where the next event may start; the end of the last whole event
        while pos is not None and pos < size:
            f.seek(pos)
            head = f.read(EVENT_HEADER.size)
            whole = False
            if len(head) == EVENT_HEADER.size:
                sync, _, ts, clen, dlen = EVENT_HEADER.unpack(head)
                stop = pos + EVENT_HEADER.size + clen + dlen
                if sync == EVENT_SYNC and 0 < clen < MAX_CHANNEL_LEN and dlen >= 0 and stop <= size:
                    body = f.read(clen + dlen)
                    whole = len(body) == clen + dlen   # the file may have shrunk meanwhile
            if not whole:
                pos = _next_sync(f, pos + 1)
                continue
            if pos > end:
                rep.skipped += pos - end
                rep.gaps += 1
            rep.events += 1
            pos = end = stop
            # a channel name that is not UTF-8 is kept (as \xNN, printable anywhere) as a foreign channel
            yield ts, body[:clen].decode("utf-8", "backslashreplace"), body[clen:]
        rep.trailing = size - end


def read_log(path, report=None):
    """Yields (log_timestamp_us, channel, message or None) for every whole event of an
    LCM log; report (a LogReport) counts what is not a whole event (see read_events)."""
    for ts, channel, data in read_events(path, report):
        yield ts, channel, decode(channel, data)


def is_lcm_log(path):
    """True when the file starts with LCM's event-log sync word."""
    with open(path, "rb") as f:
        return f.read(4) == LOG_SYNC


# ---- quaternions (w, x, y, z) ---------------------------------------------

def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def qmul(a, b):
    """Hamilton product a (x) b."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qnorm(q):
    return math.sqrt(sum(c * c for c in q))


def euler_zyx(q):
    """(roll, pitch, yaw) in rad of q_nb, aerospace ZYX: q = Rz(yaw) Ry(pitch) Rx(roll)."""
    n = qnorm(q)
    if not n > 0.0 or not math.isfinite(n):
        return (math.nan, math.nan, math.nan)
    w, x, y, z = (c / n for c in q)
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    s = max(-1.0, min(1.0, 2.0 * (w * y - z * x)))
    pitch = math.asin(s)
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return (roll, pitch, yaw)


def error_angle(q_est, q_true):
    """Rotation angle (rad) of e = conj(q_true) (x) q_est: 2 atan2(|e_v|, |e_w|); q ~ -q.
    NaN when either quaternion is zero or not finite: no rotation to compare."""
    for q in (q_est, q_true):
        n = qnorm(q)
        if not (n > 0.0 and math.isfinite(n)):
            return math.nan
    e = qmul(qconj(q_true), q_est)
    return 2.0 * math.atan2(math.sqrt(e[1] ** 2 + e[2] ** 2 + e[3] ** 2), abs(e[0]))


class SampleIndex:
    """Records of one channel (truth, IMU) by seq, for joining attitude to them.
    A record joins an attitude only when both its seq and its sample_time_us
    are the attitude's: a seq can repeat (a restarted node or simulator), and
    a record of the same seq at another sample_time_us belongs to another run,
    so such an attitude stays unjoined (counted in mismatched). Several
    records with the attitude's seq and sample_time_us (the same run recorded
    twice): the first is taken, and the join is counted as ambiguous."""

    def __init__(self):
        self.by_seq = {}
        self.mismatched = 0   # attitudes whose seq is here only at other sample_time_us: unjoined
        self.ambiguous = 0    # attitudes that matched several records: joined to the first

    def add(self, msg):
        self.by_seq.setdefault(msg.seq, []).append(msg)

    def get(self, att):
        c = self.by_seq.get(att.seq)
        if not c:
            return None
        match = [t for t in c if t.sample_time_us == att.sample_time_us]
        if not match:
            self.mismatched += 1
            return None
        if len(match) > 1:
            self.ambiguous += 1
        return match[0]

    def repeated(self):
        """Number of seqs that occur more than once."""
        return sum(1 for c in self.by_seq.values() if len(c) > 1)


# ---- monitor state ----------------------------------------------------------

class RunState:
    """What the monitor shows, fed with (time_s, channel, message) events."""

    RATE_WINDOW_S = 2.0
    JOIN_KEEP = 4096  # unjoined records kept per side (the newest, by arrival)

    def __init__(self):
        self.latest = {}
        self.counts = {ch: 0 for ch in CHANNELS}
        self.other_counts = {}
        self.undecodable = 0
        self.first_t = {}
        self.last_t = {}
        self.recent = {ch: [] for ch in CHANNELS}
        # records waiting for their partner, by (seq, sample_time_us), oldest first
        self._att_waiting = OrderedDict()
        self._truth_waiting = OrderedDict()
        self.joined = 0
        self.unjoined_dropped = 0    # records that waited for their partner beyond the JOIN_KEEP newest
        self.unjoined_replaced = 0   # waiting records repeated (same seq and time) by a later one: dropped
        self.err_invalid = 0   # joined pairs with a zero or non-finite quaternion: no error angle
        self.err_last_deg = None
        self.err_last_seq = None
        self.err_max_deg = 0.0
        self._err_sq_sum = 0.0
        self._err_sum = 0.0

    def add(self, t, channel, msg):
        """Takes one event at time t (s, bus receive time or log timestamp)."""
        if channel not in CHANNEL_TYPES:
            self.other_counts[channel] = self.other_counts.get(channel, 0) + 1
            return
        if msg is None:
            self.undecodable += 1
            return
        self.counts[channel] += 1
        self.first_t.setdefault(channel, t)
        self.last_t[channel] = t
        r = self.recent[channel]
        r.append(t)
        while r and r[0] < t - self.RATE_WINDOW_S:
            r.pop(0)
        self.latest[channel] = msg
        if channel == CH_ATTITUDE:
            self._join(att=msg)
        elif channel == CH_TRUTH:
            self._join(truth=msg)

    def _join(self, att=None, truth=None):
        """Pairs a record with the waiting one of the other side with the same seq and
        sample_time_us (a restart repeats seqs at other times), else it waits."""
        m = att if att is not None else truth
        key = (m.seq, m.sample_time_us)
        if att is not None:
            truth = self._truth_waiting.pop(key, None)
            if truth is None:
                self._keep(self._att_waiting, key, att)
                return
        else:
            att = self._att_waiting.pop(key, None)
            if att is None:
                self._keep(self._truth_waiting, key, truth)
                return
        err = math.degrees(error_angle(att.q, truth.q))
        self.joined += 1
        self.err_last_seq = att.seq   # the newest pair, whatever its seq (a restart starts again at 0)
        self.err_last_deg = err
        if not math.isfinite(err):
            self.err_invalid += 1
            return
        self._err_sum += err
        self._err_sq_sum += err * err
        self.err_max_deg = max(self.err_max_deg, err)

    def _keep(self, table, key, msg):
        """msg waits as the newest of its side; the oldest beyond JOIN_KEEP are dropped."""
        if table.pop(key, None) is not None:
            self.unjoined_replaced += 1   # a repeat of a waiting record: the later one waits
        table[key] = msg
        while len(table) > self.JOIN_KEEP:
            table.popitem(last=False)
            self.unjoined_dropped += 1

    def rate_hz(self, channel, now=None):
        """Messages per second over the last RATE_WINDOW_S seconds (before `now`)."""
        r = self.recent[channel]
        if now is not None:
            r = [x for x in r if x >= now - self.RATE_WINDOW_S]
        if len(r) < 2:
            return 0.0
        span = r[-1] - r[0]
        return (len(r) - 1) / span if span > 0 else 0.0

    def mean_rate_hz(self, channel):
        """Messages per second between the first and the last message of the channel."""
        n = self.counts[channel]
        if n < 2:
            return 0.0
        span = self.last_t[channel] - self.first_t[channel]
        return (n - 1) / span if span > 0 else 0.0

    @property
    def err_mean_deg(self):
        n = self.joined - self.err_invalid
        return self._err_sum / n if n else math.nan

    @property
    def err_rms_deg(self):
        n = self.joined - self.err_invalid
        return math.sqrt(self._err_sq_sum / n) if n else math.nan

    def snapshot(self, now=None, whole_run=False):
        """Plain-text snapshot (list of lines). whole_run: rates as means over the run."""
        L = []
        att = self.latest.get(CH_ATTITUDE)
        tru = self.latest.get(CH_TRUTH)
        imu = self.latest.get(CH_IMU)
        hl = self.latest.get(CH_HEALTH)
        sim = self.latest.get(CH_SIM)
        L.append("versor monitor")
        if att is None:
            L.append("attitude      : none received")
        else:
            r, p, y = (math.degrees(a) for a in euler_zyx(att.q))
            L.append("attitude      : seq %d  t %.6f s  status %s"
                     % (att.seq, att.sample_time_us * 1e-6, STATUS_NAMES.get(att.status, str(att.status))))
            L.append("  q_nb        : w %+.6f x %+.6f y %+.6f z %+.6f  |q| %.6f"
                     % (tuple(att.q) + (qnorm(att.q),)))
            L.append("  euler (deg) : roll %+9.3f pitch %+9.3f yaw %+9.3f" % (r, p, y))
            L.append("  rate (rad/s): %+.5f %+.5f %+.5f" % tuple(att.rate))
        if tru is not None:
            r, p, y = (math.degrees(a) for a in euler_zyx(tru.q))
            L.append("truth         : seq %d  euler (deg) roll %+9.3f pitch %+9.3f yaw %+9.3f"
                     % (tru.seq, r, p, y))
        if self.joined:
            L.append("error (deg)   : last %.6f (seq %d)  mean %.6f  rms %.6f  max %.6f  joined %d%s"
                     % (self.err_last_deg, self.err_last_seq, self.err_mean_deg,
                        self.err_rms_deg, self.err_max_deg if self.joined > self.err_invalid else math.nan,
                        self.joined, ("  (%d with a zero or non-finite q: not in mean/rms/max)" % self.err_invalid)
                        if self.err_invalid else ""))
        else:
            L.append("error (deg)   : no attitude/truth pair with the same seq and sample_time_us")
        if self.unjoined_dropped or self.unjoined_replaced:
            L.append("join          : %d records dropped unjoined (%d waited for their partner beyond the %d newest "
                     "kept per side, %d repeated by a later record of the same seq and sample_time_us)"
                     % (self.unjoined_dropped + self.unjoined_replaced, self.unjoined_dropped, self.JOIN_KEEP,
                        self.unjoined_replaced))
        if imu is not None:
            L.append("imu           : seq %d  gyro %+.5f %+.5f %+.5f rad/s  accel %+.4f %+.4f %+.4f m/s2%s  flags 0x%x"
                     % ((imu.seq,) + tuple(imu.gyro) + tuple(imu.accel)
                        + ("  mag %.2f %.2f %.2f uT" % tuple(imu.mag) if imu.has_mag else "",
                           imu.flags & 0xffffffff)))
        if hl is not None:
            L.append("node health   :")
            L.append(frames_line(hl))
            L.append(samples_line(hl))
            for i in range(0, len(HEALTH_FIELDS), 3):
                L.append("  " + "  ".join("%-20s %9d" % (f, getattr(hl, f))
                                          for f in HEALTH_FIELDS[i:i + 3]))
        if sim is not None:
            L.append("simulator     : scenario %s  sim_time %.3f s  frames %d  samples %d  faults %d%s"
                     % (sim.scenario, sim.sim_time, sim.frames_sent, sim.samples_sent,
                        sim.faults_injected, "  DONE" if sim.done else ""))
        L.append("messages      : " + "  ".join(
            "%s %d @ %.1f Hz" % (ch[len("VERSOR_"):].lower(), self.counts[ch],
                                 self.mean_rate_hz(ch) if whole_run else self.rate_hz(ch, now))
            for ch in CHANNELS))
        if self.other_counts or self.undecodable:
            L.append("other         : %s  undecodable %d" % (
                " ".join("%s=%d" % kv for kv in sorted(self.other_counts.items())) or "-",
                self.undecodable))
        return L
