#!/usr/bin/env bash
# Runs inside the vcan-run VM, chrooted in the host's root (see init): takes
# the caller's environment, working directory and command from the control
# directory $1, sets up the network, sends stdout/stderr to files there
# (vcan-run streams them back) and execs the command.
ctl=$1
read -r t_chroot _ < /proc/uptime
here=${BASH_SOURCE[0]%/*}   # (each exec costs ~0.1 s here: builtins only)
while IFS= read -r -d '' kv; do
  case ${kv%%=*} in BASH_FUNC_*|SHLVL|PWD|OLDPWD|_) continue ;; esac
  export "$kv" 2>/dev/null || true
done < "$ctl/env"
( . "$here/netsetup.sh" ) || { echo "vcan-run(guest): network setup failed" >&2; exit 125; }
# /tmp is a fresh tmpfs here: recreate the caller's TMPDIR when it lived there.
[ -n "${TMPDIR:-}" ] && [ ! -d "$TMPDIR" ] && mkdir -p "$TMPDIR" 2>/dev/null
mapfile -d '' -t argv < "$ctl/argv"
cwd=$(< "$ctl/cwd")
cd "$cwd" || { echo "vcan-run(guest): cannot cd to $cwd" >&2; exit 125; }
exec </dev/null
if [ -f "$ctl/merge" ]; then exec >>"$ctl/out" 2>&1
else exec >>"$ctl/out" 2>>"$ctl/err"; fi
read -r t_cmd _ < /proc/uptime
echo "guest uptime (s): chroot $t_chroot, command $t_cmd" >> "$ctl/timing"
: > "$ctl/started"
exec "${argv[@]}"
