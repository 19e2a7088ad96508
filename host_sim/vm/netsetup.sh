#!/usr/bin/env bash
# Network of a vcan-run sandbox (a fresh network namespace or the VM):
# loopback up with multicast and the 224.0.0.0/4 route LCM's UDP multicast
# needs, and vcan0, vcan1 up with mtu 72 (CAN FD). One `ip -batch` (each exec
# of ip costs ~0.1 s in the VM). Fails loudly.
set -euo pipefail
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH
{
  echo "link set lo up"
  echo "link set lo multicast on"
  echo "route add 224.0.0.0/4 dev lo"
  for i in ${VCAN_RUN_IFACES-vcan0 vcan1}; do
    echo "link add dev $i type vcan"
    echo "link set $i mtu 72"
    echo "link set $i up"
  done
} | ip -batch -
