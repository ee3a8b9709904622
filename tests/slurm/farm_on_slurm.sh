#!/usr/bin/env bash
# farm_on_slurm.sh — tools/farm on a real Slurm (CTest: Slurm.FarmFourPiecesOnOneNode). Starts
# a one-node cluster from configs in a temporary directory (munged with its own key and
# socket, slurmctld and slurmd as root, no systemd: proctrack/linuxproc, task/none, the
# cgroup plugin pinned), renders a 4-piece image with tools/farm --wait, kills one piece's
# task with SIGKILL once it has written a checkpoint, and checks that tools/farm finds the
# gap by coverage, resubmits that index alone (which resumes the checkpoint), merges, and
# that the image equals the unsplit render bit for bit. The cluster is shut down on every
# exit (trap) and no daemon of it may be left. Exit 77 (CTest: skipped) with the reason when
# it cannot run here: not root, or the Debian packages missing and not installable.
#
#   tests/slurm/farm_on_slurm.sh BUILD/drt SOURCE_DIR
set -euo pipefail
DRT=$1
SRC=$2
SKIP=77
skip() {
  echo "SKIPPED: $*"
  exit $SKIP
}
say() { echo "farm_on_slurm: $*"; }

[ "$(id -u)" = 0 ] || skip "not root (munged, slurmctld and slurmd run as root in this test)"
packages=(slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  command -v apt-get >/dev/null || skip "packages ${missing[*]} missing and no apt-get"
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null 2>&1; then
    apt-get update -qq >/dev/null 2>&1 || true
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null 2>&1 ||
      skip "packages ${missing[*]} missing and apt-get could not install them"
  fi
fi

T=$(mktemp -d /tmp/drt-slurm.XXXXXX)
chmod 755 "$T" # munged wants every directory above its socket searchable
mkdir -p "$T"/{run,munge,state,spool,log,out}
chmod 700 "$T/munge"
# The daemons run in the foreground as this script's children, so it can wait for them.
declare -A daemons=()
alive() { [ -n "$(ps -o stat= -p "$1" 2>/dev/null | grep -v '^Z')" ]; }
# Processes of this cluster that outlived it: what slurmd started (slurmstepd, job scripts)
# carries this cluster's SLURM_CONF in its environment.
strays() {
  grep -lsaF "SLURM_CONF=$T/slurm.conf" /proc/[0-9]*/environ 2>/dev/null |
    cut -d/ -f3 | while read -r pid; do alive "$pid" && [ "$pid" != $$ ] && echo "$pid"; done
}
cleanup() {
  local rc=$?
  set +e
  [ -n "${farm:-}" ] && kill "$farm" 2>/dev/null
  if [ -f "$T/slurm.conf" ]; then SLURM_CONF="$T/slurm.conf" scontrol shutdown >/dev/null 2>&1; fi
  # Each daemon: gone within 20 s of the shutdown (munged: of SIGTERM), else killed, a failure.
  for name in slurmd slurmctld munged; do
    pid=${daemons[$name]:-}
    [ -n "$pid" ] || continue
    [ $name = munged ] && kill "$pid" 2>/dev/null
    for _ in $(seq 200); do alive "$pid" || break; sleep 0.1; done
    if alive "$pid"; then
      echo "farm_on_slurm: $name ($pid) did not stop; killed" >&2
      kill -9 "$pid" 2>/dev/null
      [ $rc -eq 0 ] && rc=1
    fi
    wait "$pid" 2>/dev/null
  done
  left=$(strays)
  if [ -n "$left" ]; then
    echo "farm_on_slurm: processes of the cluster left running: $left; killed" >&2
    kill -9 $left 2>/dev/null
    [ $rc -eq 0 ] && rc=1
  fi
  if [ $rc -ne 0 ] && [ $rc -ne $SKIP ]; then
    for f in "$T"/log/* "$T"/out/*.log "$T"/out/*.farm/logs/*.log; do
      [ -f "$f" ] && { echo "---- $f"; tail -n 20 "$f"; }
    done
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT

free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$((ctld_port + 1))

# munged with its own key and socket: nothing under /etc or /run is used or changed.
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$T/munge/munge.key"
/usr/sbin/munged --foreground --socket="$T/run/munge.sock" --key-file="$T/munge/munge.key" \
  --log-file="$T/log/munged.log" --pid-file="$T/run/munged.pid" --seed-file="$T/munge/seed" 2>>"$T/log/munged.out" &
daemons[munged]=$!
timeout 20 sh -c "until [ -S '$T/run/munge.sock' ]; do sleep 0.1; done"
munge --socket="$T/run/munge.sock" -n | unmunge --socket="$T/run/munge.sock" >/dev/null

# cgroup/v2 is what a cgroup2 mount offers (IgnoreSystemd: no systemd here); else cgroup/v1
# (autodetect fails inside containers). Neither is used for tracking: proctrack/linuxproc.
if [ "$(stat -fc %T /sys/fs/cgroup 2>/dev/null)" = cgroup2fs ]; then
  printf 'CgroupPlugin=cgroup/v2\nIgnoreSystemd=yes\n' >"$T/cgroup.conf"
else
  echo 'CgroupPlugin=cgroup/v1' >"$T/cgroup.conf"
fi
node=$(hostname -s)
cat >"$T/slurm.conf" <<EOF
ClusterName=drtci
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/run/munge.sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/run/slurmctld.pid
SlurmdPidFile=$T/run/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=30 State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >>"$T/log/slurmctld.out" 2>&1 &
daemons[slurmctld]=$!
slurmd -D -f "$SLURM_CONF" >>"$T/log/slurmd.out" 2>&1 &
daemons[slurmd]=$!
timeout 60 sh -c 'until sinfo -h -o %t 2>/dev/null | grep -qx idle; do sleep 0.5; done' || {
  echo "farm_on_slurm: the node did not become idle in 60 s" >&2
  exit 1
}
say "cluster up (ports $ctld_port, $slurmd_port)"

# The render: 4 pieces of 512 samples, each about two seconds on lavapipe (7 s unsplit, on the
# kernel of 2026-12-21): long enough that piece 2 is still rendering when the script sees its
# first checkpoint (passes aim at the 0.2 s checkpoint interval) and kills it, on an idle
# machine as on a loaded one. At 128 samples a piece the kernel had grown fast enough that,
# under ctest -j2, piece 2 once finished between its checkpoint and the kill.
scene="$SRC/scenes/default.gltf"
opts=(--width 96 --height 64 --max-bounces 3 --seed 5)
spp=2048
"$DRT" render "$scene" "${opts[@]}" --spp $spp --out "$T/out/unsplit.exr"
say "unsplit render done"

out="$T/out/image.exr"
job="$T/out/image.farm"
"$SRC/tools/farm" "$scene" --spp $spp --pieces 4 "${opts[@]}" --out "$out" --partition ci \
  --throttle 2 --checkpoint 0.2 --wait --retries 2 --drt "$DRT" >"$T/out/farm.log" 2>&1 &
farm=$!

# Kill piece 2's task (SIGKILL: no checkpoint at exit) once it has written a checkpoint.
array=""
for _ in $(seq 600); do
  array=$(sed -n 's/^tools\/farm: pieces 0-3 are job \([0-9]*\),.*/\1/p' "$T/out/farm.log")
  [ -n "$array" ] && [ -f "$job/piece-2.partial.exr" ] && break
  kill -0 $farm 2>/dev/null || break
  sleep 0.1
done
[ -f "$job/piece-2.partial.exr" ] || {
  echo "farm_on_slurm: piece 2 never wrote a checkpoint" >&2
  cat "$T/out/farm.log" >&2
  exit 1
}
scancel --full --signal=KILL "${array}_2"
say "killed piece 2 (task ${array}_2) with SIGKILL"

rc=0
wait $farm || rc=$?
cat "$T/out/farm.log"
[ $rc -eq 0 ] || {
  echo "farm_on_slurm: tools/farm failed ($rc)" >&2
  exit 1
}
grep -q "^tools/farm: piece 2 did not finish" "$T/out/farm.log" || {
  echo "farm_on_slurm: tools/farm did not find piece 2 missing" >&2
  exit 1
}
grep -q "^tools/farm: piece 2 is job " "$T/out/farm.log" || {
  echo "farm_on_slurm: tools/farm did not resubmit piece 2 alone" >&2
  exit 1
}
grep -q "^drt: resuming $job/piece-2.partial.exr: " "$job/logs/piece-2.log" || {
  echo "farm_on_slurm: the resubmitted piece 2 did not resume its checkpoint" >&2
  exit 1
}
cmp "$T/out/unsplit.exr" "$out" || {
  echo "farm_on_slurm: the farm's image differs from the unsplit render" >&2
  exit 1
}
say "the merged image equals the unsplit render bit for bit"
