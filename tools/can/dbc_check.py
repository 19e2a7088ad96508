#!/usr/bin/env python3
"""Checks tools/can/versor_imu.dbc against the C encoder (`make test-dbc`).

Reads a `candump -L` log written by build/can/dbc_frames and the JSON lines of
what the encoder was given, decodes every frame with cantools through the DBC
and compares every signal of every message with the value expected from the
encoder's input, independently of the C code: saturation to +-32767 / +-(2^31-1)
LSB with clip bits, NaN -> 0 with the valid bit clear, counters, flags, and the
CRC-8H2F / CRC-16/CCITT-FALSE recomputed here. Numeric signals must agree within
half an LSB (the encoder rounds to nearest) plus four float32 ulps of the
value (the encoder works in float; this matters for the FD int32 signals,
whose LSB is finer than float above 2^24 LSB). Also checks the DBC itself: frame
formats, lengths, cycle times, signal layout covering every byte.

usage: dbc_check.py DBC LOG EXPECTED
"""
import json
import math
import sys

import cantools
from cantools.logreader import Parser

GYRO_LSB = 2000.0 * math.pi / 180.0 / 32767.0
ACCEL_LSB = 16.0 * 9.80665 / 32767.0
IDS = {"IMU_TIME": 0x080, "IMU_GYRO": 0x081, "IMU_ACCEL": 0x082, "IMU_MAG": 0x083, "IMU_SAMPLE_FD": 0x0C0}
CYCLE_MS = {"IMU_TIME": 1, "IMU_GYRO": 1, "IMU_ACCEL": 1, "IMU_MAG": 10, "IMU_SAMPLE_FD": 1}


def crc8h2f(data):
    reg = 0xFF
    for b in data:
        reg ^= b
        for _ in range(8):
            reg = ((reg << 1) ^ 0x2F) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg ^ 0xFF


def crc16_ccitt_false(data):
    reg = 0xFFFF
    for b in data:
        reg ^= b << 8
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1021) & 0xFFFF if reg & 0x8000 else (reg << 1) & 0xFFFF
    return reg


def f32_ulp(v):
    if v == 0 or not math.isfinite(v):
        return 0.0
    return 2.0 ** (math.floor(math.log2(abs(v))) - 23)


def half_lsb(v, lsb):
    """Tolerance for a value v sent at this LSB: rounding plus float32 work."""
    return 0.5 * lsb + 4.0 * f32_ulp(v)


def quant(v, lsb, limit):
    """(physical value sent, clipped, nan) for input v at this LSB and raw limit."""
    if math.isnan(v):
        return 0.0, False, True
    if math.isinf(v):
        return math.copysign(limit * lsb, v), True, False
    r = round(v / lsb)
    if abs(r) > limit:
        return math.copysign(limit * lsb, v), True, False
    return v, False, False


def check_layout(db, errors):
    for name, fid in IDS.items():
        m = db.get_message_by_name(name)
        fd = name == "IMU_SAMPLE_FD"
        want_len = 48 if fd else 8
        if m.frame_id != fid or m.length != want_len or m.is_fd != fd or m.is_extended_frame:
            errors.append(f"{name}: id {m.frame_id:#x} len {m.length} fd {m.is_fd}")
        if m.cycle_time != CYCLE_MS[name]:
            errors.append(f"{name}: cycle time {m.cycle_time}, want {CYCLE_MS[name]}")
        bits = [0] * (8 * m.length)
        for s in m.signals:
            if s.byte_order != "little_endian":
                errors.append(f"{name}.{s.name}: not little-endian")
            for b in range(s.start, s.start + s.length):
                bits[b] += 1
        if any(c != 1 for c in bits):
            errors.append(f"{name}: signals do not cover every bit exactly once")


def expect_classic(s, name):
    """Expected signal values (physical) of one classic message for sample s."""
    counter = s["counter"] % 15
    if name == "IMU_TIME":
        flags = (s["flags"] & 0x0F) | (1 if s["has_mag"] else 0)
        return {"time_us": s["time_us"] & 0xFFFFFFFF, "seq": s["seq"] & 0xFFFF, "counter": counter,
                "flag_mag": flags & 1, "flag_fault": (flags >> 1) & 1, "flag_reserved": (flags >> 2) & 3}, {}
    key, lsb, prefix, vbit, clipshift = {
        "IMU_GYRO": ("gyro", GYRO_LSB, "gyro", 1, 0),
        "IMU_ACCEL": ("accel", ACCEL_LSB, "accel", 2, 3),
        "IMU_MAG": ("mag", 0.01, "mag", 4, 6)}[name]
    exp, tol = {"counter": counter}, {}
    nan_any = False
    for i, axis in enumerate("xyz"):
        v, clipped, nan = quant(s[key][i], lsb, 32767)
        nan_any |= nan
        exp[f"{prefix}_{axis}"] = v
        tol[f"{prefix}_{axis}"] = half_lsb(v, lsb)
        exp[f"clip_{axis}"] = 1 if (clipped or (s["clip"] >> (clipshift + i)) & 1) else 0
    exp["valid"] = 1 if (s["valid"] & vbit) and not nan_any else 0
    return exp, tol


def expect_fd(s):
    exp, tol = {"counter": s["counter"] & 0xFF, "seq": s["seq"], "time_us": s["time_us"]}, {}
    flags_in = s["flags"] & 0x0F
    for key, prefix, lsb, vbit, clipmask in (("dtheta", "dtheta", 1e-9, 1, 0x007), ("dvel", "dvel", 1e-7, 2, 0x038)):
        nan_any, clip_any = False, (s["clip"] & clipmask) != 0
        for i, axis in enumerate("xyz"):
            v, clipped, nan = quant(s[key][i], lsb, 2147483647)
            nan_any |= nan
            clip_any |= clipped
            exp[f"{prefix}_{axis}"] = v
            tol[f"{prefix}_{axis}"] = half_lsb(v, lsb)
        exp[f"{prefix}_valid"] = 1 if (s["valid"] & vbit) and not nan_any else 0
        exp[f"{prefix}_clip"] = 1 if clip_any else 0
    mag = s["has_mag"] and (s["valid"] & 4) and not any(math.isnan(x) for x in s["mag"])
    for i, axis in enumerate("xyz"):
        exp[f"mag_{axis}"] = quant(s["mag"][i], 0.01, 32767)[0] if mag else -327.68
        tol[f"mag_{axis}"] = half_lsb(exp[f"mag_{axis}"], 0.01)
    temp_ok = s["has_temp"] and not math.isnan(s["temp"])
    exp["temperature"] = quant(s["temp"], 0.01, 32767)[0] if temp_ok else -327.68
    tol["temperature"] = half_lsb(exp["temperature"], 0.01)
    flags = (flags_in & ~1) | (1 if mag else 0)
    exp["flag_mag"], exp["flag_fault"], exp["flag_reserved"] = flags & 1, (flags >> 1) & 1, (flags >> 2) & 3
    return exp, tol


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    db = cantools.database.load_file(sys.argv[1])
    errors = []
    check_layout(db, errors)
    samples = [json.loads(line) for line in open(sys.argv[3])]
    with open(sys.argv[2]) as f:
        frames = [fr for fr in Parser(f) if fr is not None]
    want_frames = sum(s["frames"] for s in samples)
    if not samples or not frames:
        errors.append(f"nothing to compare: {len(samples)} samples, {len(frames)} frames")
    if len(frames) != want_frames:
        errors.append(f"log has {len(frames)} frames, expected {want_frames}")
    compared = 0
    it = iter(frames)
    for n, s in enumerate(samples):
        for k in range(s["frames"]):
            fr = next(it, None)
            if fr is None:
                break
            try:
                msg = db.get_message_by_frame_id(fr.frame_id)
            except KeyError:
                errors.append(f"sample {n}: frame id {fr.frame_id:#x} is not in the DBC")
                continue
            data = bytes(fr.data)
            if msg.is_fd != (s["kind"] == "delta") or len(data) != msg.length:
                errors.append(f"sample {n}: frame {fr.frame_id:#x} format/length")
                continue
            got = db.decode_message(fr.frame_id, data, decode_choices=False, scaling=True)
            if s["kind"] == "delta":
                exp, tol = expect_fd(s)
                exp["crc16"] = crc16_ccitt_false(bytes([fr.frame_id & 0xFF, fr.frame_id >> 8]) + data[2:48])
            else:
                name = ["IMU_TIME", "IMU_GYRO", "IMU_ACCEL", "IMU_MAG"][k]
                if msg.name != name:
                    errors.append(f"sample {n}: frame {k} is {msg.name}, want {name}")
                    continue
                exp, tol = expect_classic(s, name)
                exp["crc"] = crc8h2f(bytes([fr.frame_id & 0xFF, fr.frame_id >> 8]) + data[:7])
            if set(got) != set(exp):
                errors.append(f"sample {n} {msg.name}: signals {sorted(set(got) ^ set(exp))} not compared")
            for sig, want in exp.items():
                have = got.get(sig)
                t = tol.get(sig, 0)
                ok = have is not None and (abs(have - want) <= t * (1 + 1e-9) if t else have == want)
                compared += 1
                if not ok:
                    errors.append(f"sample {n} {msg.name}.{sig}: decoded {have}, expected {want} (tol {t})")
    for e in errors[:30]:
        print("dbc-check: FAIL", e)
    print(f"dbc-check: {len(samples)} samples, {len(frames)} frames, {compared} signals compared, "
          f"{len(errors)} mismatches")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
