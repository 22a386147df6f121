#!/usr/bin/env bash
# Starts one role of a cosim run on this machine, as `cosim run` does through a host's
# `launch:` prefix (docs/multi-host.md). The process stays in the foreground (exec), so a
# supervisor (systemd, ssh, the launcher) sees its exit code and can stop it with SIGTERM.
#
# Usage: deploy/host/start-participant.sh ROLE SCENARIO DOMAIN RUN_ID [SERVICE OPTIONS...]
#   ROLE      orchestrator, logger, motor, vehicle or terrain
#   SCENARIO  the run's scenario file (the same text on every host: it holds `network:`)
#   DOMAIN    the DDS domain id (0..232), the same on every host
#   RUN_ID    the run id, the same on every host
#   SERVICE OPTIONS are passed on: --db FILE (the logger needs it), --log-level L,
#   --realtime-factor F.
# The binaries are looked up in $COSIM_BINDIR, else build/services of this checkout, else PATH.
set -euo pipefail

if [ $# -lt 4 ]; then
  sed -n '6,13p' "$0" >&2
  exit 2
fi
role=$1 scenario=$2 domain=$3 run_id=$4
shift 4

case "$role" in
  orchestrator|logger|motor|vehicle|terrain) ;;
  *) echo "start-participant: unknown role '$role' (orchestrator, logger, motor, vehicle, terrain)" >&2; exit 2 ;;
esac
if [ ! -r "$scenario" ]; then
  echo "start-participant: cannot read scenario $scenario" >&2
  exit 2
fi
if [ "$role" = logger ] && [[ " $* " != *" --db "* ]]; then
  echo "start-participant: the logger needs --db FILE (where to record the run)" >&2
  exit 2
fi

root=$(cd "$(dirname "$0")/../.." && pwd)
binary=cosim-$role
if [ -n "${COSIM_BINDIR:-}" ]; then
  binary=$COSIM_BINDIR/cosim-$role
elif [ -x "$root/build/services/cosim-$role" ]; then
  binary=$root/build/services/cosim-$role
fi

exec "$binary" --scenario "$scenario" --domain "$domain" --run-id "$run_id" "$@"
