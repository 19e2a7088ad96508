#!/usr/bin/env python3
"""Checks that `candump vcan0 | python -m cantools decode tools/can/versor_imu.dbc`
decodes every frame (`make test-dbc`): the message names in cantools' output
must be, in order, the names of the identifiers in the candump input.

usage: decoded_check.py CANDUMP_TXT DECODED_TXT
"""
import re
import sys

NAMES = {0x080: "IMU_TIME", 0x081: "IMU_GYRO", 0x082: "IMU_ACCEL", 0x083: "IMU_MAG", 0x0C0: "IMU_SAMPLE_FD"}


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    want = []
    for line in open(sys.argv[1]):
        if line.strip():
            f = line.split()
            try:
                want.append(NAMES.get(int(f[1], 16), "?"))
            except (IndexError, ValueError):
                want.append("?")   # not a candump line: fails below
    got = re.findall(r"^(IMU_\w+)\($", open(sys.argv[2]).read(), flags=re.M)
    nsig = len(re.findall(r"^    \w+: ", open(sys.argv[2]).read(), flags=re.M))
    ok = got == want and "?" not in want and len(want) > 0   # nothing dumped is a failure too
    print(f"decoded-check: {len(want)} candump lines, {len(got)} messages decoded by cantools, "
          f"{nsig} signal lines: {'ok' if ok else 'FAIL'}")
    if not ok:
        for i, (a, b) in enumerate(zip(want, got)):
            if a != b:
                print(f"decoded-check: first difference at frame {i}: {b}, want {a}")
                break
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
