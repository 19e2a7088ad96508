#!/bin/sh
# Runs "$@" in a new, private network namespace whose loopback carries the
# LCM multicast route, so that test traffic never leaves this process tree.
# Needs root (or unprivileged user namespaces: then it maps root with -r).
set -e
if [ "$(id -u)" -eq 0 ]; then ns="unshare -n"; else ns="unshare -r -n"; fi
exec $ns sh -c 'ip link set lo up && ip link set lo multicast on &&
  ip route add 224.0.0.0/4 dev lo && exec "$@"' netns "$@"
