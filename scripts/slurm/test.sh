#!/usr/bin/env bash
# The study on a real Slurm: installs Debian's slurm-wlm and munge if missing (needs root and,
# for that one step, the Debian package archive), then, inside a loopback-only network
# namespace (scripts/in-netns.sh), starts a one-node cluster on 127.0.0.1 (munged, slurmctld,
# slurmd; config, keys, state and logs in a temporary folder) and checks:
#
# 1. a --quick study made by a job array (scripts/slurm/submit.sh, one run per task, one CPU
#    each) equals a local `replicate --quick` of the same seed: every run folder file byte for
#    byte (timing.json's wall_seconds and steps_per_second aside) and REPORT.md (its wall-time
#    line aside);
# 2. a study disturbed mid-way (one running task cancelled, i.e. SIGTERM, another's process
#    killed outright with SIGKILL, which leaves a claim that goes stale, and a pending task
#    cancelled) is finished by resubmitting what is not complete (submit.sh --todo), and then
#    equals the undisturbed one the same way.
#
# Every daemon it started is stopped on exit (by the pids in their pid files). Needs the
# release binary: cargo build --release -p evolver_node (scripts/test.sh builds it).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
started=$SECONDS

if [[ "${1:-}" != --in-netns ]]; then
  if ((EUID != 0)); then
    echo "slurm test: needs root (it installs packages and starts slurmd)" >&2
    exit 1
  fi
  if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
    ! command -v munged >/dev/null || ! command -v sbatch >/dev/null; then
    echo "== slurm test: installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
  fi
  exec "$root/scripts/in-netns.sh" "$0" --in-netns
fi

# Slurm's daemons look up their listening address with getaddrinfo(AF_INET, AI_ADDRCONFIG),
# which fails while the namespace's only IPv4 address is 127.0.0.1: give loopback a second,
# link-local one (still loopback: nothing can leave the namespace through it).
ip addr add 169.254.77.1/32 dev lo

evolver="$(realpath "${CARGO_TARGET_DIR:-$root/target}")/release/evolver_node"
if [[ ! -x "$evolver" ]]; then
  echo "slurm test: $evolver is not built (cargo build --release -p evolver_node)" >&2
  exit 1
fi
export EVOLVER="$evolver"
STUDY=(--quick --seed 7)
tmp="$(mktemp -d /tmp/slurm-test.XXXXXX)"
chmod 700 "$tmp"
export SLURM_CONF="$tmp/slurm.conf"

stop_pidfile() {
  local file="$1" pid
  [[ -s "$file" ]] || return 0
  pid="$(cat "$file")"
  kill -TERM "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
}
cleanup() {
  local status=$?
  if [[ -s "$tmp/slurmctld.pid" ]] && kill -0 "$(cat "$tmp/slurmctld.pid")" 2>/dev/null; then
    timeout 20 scancel --quiet --user=root 2>/dev/null || true
  fi
  stop_pidfile "$tmp/slurmd.pid"
  stop_pidfile "$tmp/slurmctld.pid"
  stop_pidfile "$tmp/munge/munged.pid"
  if ((status != 0)); then
    echo "== slurm test FAILED; daemon logs:" >&2
    tail -n 20 "$tmp"/*.log "$tmp"/munge/*.log 2>/dev/null >&2 || true
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT

echo "== slurm test: a one-node cluster on 127.0.0.1 in $tmp"
mkdir -m 700 "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/logs"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed" 2>/dev/null
host="$(hostname -s)"
cat >"$SLURM_CONF" <<CONF
ClusterName=snn-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${SLURM_TEST_CTLD_PORT:-16817}
SlurmdPort=${SLURM_TEST_SLURMD_PORT:-16818}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
KillWait=10
MinJobAge=600
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld
slurmd
node_state() { timeout 5 sinfo -h -o %T 2>/dev/null || true; }
for _ in $(seq 60); do
  [[ "$(node_state)" == idle ]] && break
  sleep 0.5
done
if [[ "$(node_state)" != idle ]]; then
  echo "slurm test: the node did not come up (sinfo: $(node_state))" >&2
  exit 1
fi
echo "   node $host idle after $((SECONDS - started)) s"

# Waits until job $1 has no task left in the queue (at most $2 seconds).
wait_job() {
  local job="$1" limit="$2" t0=$SECONDS
  while [[ -n "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]]; do
    if ((SECONDS - t0 > limit)); then
      echo "slurm test: job $job still queued after $limit s" >&2
      squeue >&2
      exit 1
    fi
    sleep 1
  done
}
complete_runs() { find "$1/runs" -mindepth 2 -maxdepth 2 -name summary.json 2>/dev/null | wc -l; }
# Run folders and REPORT.md of $1 and $2 equal, wall times aside.
same_study() {
  python3 - "$1" "$2" <<'PY'
import json, pathlib, sys
a, b = (pathlib.Path(p) for p in sys.argv[1:3])
def runs(root):
    out = {}
    for f in sorted((root / "runs").rglob("*")):
        if f.is_dir():
            continue
        data = f.read_bytes()
        if f.name == "timing.json":
            v = json.loads(data)
            for k in ("wall_seconds", "steps_per_second"):
                assert k in v, f
                v[k] = None
            data = json.dumps(v, sort_keys=True).encode()
        out[str(f.relative_to(root))] = data
    return out
def report(root):
    lines = (root / "REPORT.md").read_text().splitlines()
    return [l for l in lines if not l.startswith("- Wall time")]
ra, rb = runs(a), runs(b)
if ra != rb:
    diff = sorted(k for k in ra.keys() | rb.keys() if ra.get(k) != rb.get(k))
    sys.exit(f"run folders differ: {diff[:10]}")
if report(a) != report(b):
    sys.exit("REPORT.md differs beyond its wall-time line")
print(f"   {len(ra)} run files and REPORT.md equal ({a.name} = {b.name})")
PY
}

t0=$SECONDS
echo "== local replicate ${STUDY[*]}"
"$evolver" replicate "${STUDY[@]}" --jobs 2 --out "$tmp/local" 2>"$tmp/logs/local.err"
"$evolver" report "$tmp/local" >/dev/null 2>&1
echo "   $(complete_runs "$tmp/local") runs in $((SECONDS - t0)) s"

cd "$tmp/logs"
t0=$SECONDS
echo "== the same study as a Slurm job array"
job="$("$root/scripts/slurm/submit.sh" -- "${STUDY[@]}" --out "$tmp/array")"
wait_job "$job" 900
"$evolver" report "$tmp/array" >/dev/null 2>&1
echo "   job $job: $(complete_runs "$tmp/array") runs in $((SECONDS - t0)) s"
same_study "$tmp/local" "$tmp/array"

t0=$SECONDS
echo "== a study disturbed mid-way, then finished by resubmitting"
DISTURBED=("${STUDY[@]}" --claim-stale 10)
job="$("$root/scripts/slurm/submit.sh" -- "${DISTURBED[@]}" --out "$tmp/disturbed")"
# Disturb once two runs are complete and two are claimed (a task that is RUNNING may not have
# claimed its run yet): array task i makes plan index i, the first column of --list.
claimed() { find "$tmp/disturbed/runs" -maxdepth 1 -name '*.claim' 2>/dev/null | wc -l; }
until (($(complete_runs "$tmp/disturbed") >= 2)) && (($(claimed) >= 2)); do
  if [[ -z "$(squeue -h -j "$job" -o %i)" ]]; then
    echo "slurm test: job $job ended before it could be disturbed" >&2
    exit 1
  fi
  sleep 0.1
done
mapfile -t held < <("$evolver" replicate "${DISTURBED[@]}" --out "$tmp/disturbed" --list |
  awk -F'\t' '$6 ~ /^claimed/ { print $1 "\t" $5 }')
pending="$(squeue -h -j "$job" -t PENDING -r -o %i | tail -n 1)"
# scancel, whatever the signal, ends a task with SIGTERM first (then SIGKILL after KillWait);
# a task killed outright (OOM killer, lost node) is its process getting SIGKILL: the pid is
# in the claim it holds.
scancel "${job}_${held[0]%%$'\t'*}"
victim="$(jq -r .pid "$tmp/disturbed/runs/${held[1]#*$'\t'}.claim")"
kill -KILL "$victim"
if [[ -n "$pending" ]]; then scancel "$pending"; fi
echo "   cancelled ${job}_${held[0]%%$'\t'*}, SIGKILLed ${job}_${held[1]%%$'\t'*} (pid $victim), cancelled pending ${pending:-none}"
wait_job "$job" 900
made="$(complete_runs "$tmp/disturbed")"
claims="$(find "$tmp/disturbed/runs" -maxdepth 1 -name '*.claim' | wc -l)"
echo "   after the first job: $made of 18 runs complete, $claims claim(s) left by the killed task"
if ((made >= 18 || claims != 1)); then
  echo "slurm test: the disturbance did not leave the study unfinished with one stale claim" >&2
  exit 1
fi
job="$("$root/scripts/slurm/submit.sh" --todo -- "${DISTURBED[@]}" --out "$tmp/disturbed")"
wait_job "$job" 900
if ! grep -q "took over the stale claim" slurm-"$job"_*.out; then
  echo "slurm test: no resubmitted task took over the stale claim" >&2
  exit 1
fi
left="$(find "$tmp/disturbed/runs" -mindepth 1 -maxdepth 1 -name '.*' -o -name '*.claim' | wc -l)"
if ((left != 0)); then
  echo "slurm test: $left claim or partial folder(s) left in the finished study" >&2
  exit 1
fi
"$evolver" report "$tmp/disturbed" >/dev/null 2>&1
echo "   resubmitted as job $job: $(complete_runs "$tmp/disturbed") runs, $((SECONDS - t0)) s in all"
same_study "$tmp/array" "$tmp/disturbed"
same_study "$tmp/local" "$tmp/disturbed"
echo "== slurm test passed in $((SECONDS - started)) s"
