#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# check-slurm.sh -- `make check-slurm`: the FES sweep of
# examples/experiments/fes-sweep through a real single-node Slurm: munged,
# slurmctld and slurmd started here on 127.0.0.1 with a generated slurm.conf
# and munge key in a temporary folder, an srun job and the sweep as an
# sbatch --array job (slurm.sh), whose summary must be byte-identical to the
# serial `make -j1` run; everything is stopped and removed afterwards.
# Skips (exit 0, "check-slurm: skipped: ...") where Slurm cannot start here:
# not root (slurmd runs jobs as their user), or the daemons missing.
# Needs MSK_BIN.  Bounded: each wait is at most 60 s, the whole job array
# at most 300 s.
set -u
cd "$(dirname "$0")/.." || exit 1
BIN=${MSK_BIN:?check-slurm: MSK_BIN not set}
say() { echo "check-slurm: $*"; }
skip() { say "skipped: $*"; exit 0; }
[ "$(id -u)" -eq 0 ] || skip "not root (slurmd must be root to run jobs as their user)"
for c in munged munge slurmctld slurmd sbatch srun sinfo scontrol; do
	command -v "$c" > /dev/null 2>&1 || skip "$c not installed (Debian: munge slurmctld slurmd slurm-client)"
done
T=$(mktemp -d "${TMPDIR:-/tmp}/msk-slurm.XXXXXX") || exit 1
chmod 755 "$T"   # munged wants its socket's folder reachable by all
cleanup() {
	for p in slurmd slurmctld; do
		[ -s "$T/$p.pid" ] && kill "$(cat "$T/$p.pid")" 2> /dev/null
	done
	[ -S "$T/munge.sock" ] && munged -s --socket="$T/munge.sock" > /dev/null 2>&1
	i=0
	while [ $i -lt 20 ] && { pidalive slurmd || pidalive slurmctld; }; do sleep 0.5; i=$((i + 1)); done
	rm -rf "$T"
}
pidalive() { [ -s "$T/$1.pid" ] && kill -0 "$(cat "$T/$1.pid")" 2> /dev/null; }
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
fail() { say "FAIL: $*"; for f in "$T"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -20 "$f"; }; done; exit 1; }

# munge: a fresh key, its own socket
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 2> /dev/null && chmod 400 "$T/munge.key"
munged --force --socket="$T/munge.sock" --key-file="$T/munge.key" --log-file="$T/munged.log" \
	--pid-file="$T/munged.pid" --seed-file="$T/munged.seed" || skip "munged does not start here ($(tail -1 "$T/munged.log" 2>/dev/null))"
munge -S "$T/munge.sock" -n | unmunge -S "$T/munge.sock" > /dev/null || fail "munge cannot encode and decode a credential"

# slurm: one node, this host, on 127.0.0.1, ports from the process id
H=$(hostname -s 2>/dev/null || echo localhost)
P=$((17000 + ($$ % 1000) * 2))
mkdir -p "$T/state" "$T/spool"
cat > "$T/slurm.conf" <<CONF
ClusterName=msk
SlurmctldHost=$H(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$P
SlurmdPort=$((P + 1))
AuthType=auth/munge
AuthInfo=socket=$T/munge.sock
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$H NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=msk Nodes=ALL Default=YES MaxTime=10 State=UP
CONF
SLURM_CONF="$T/slurm.conf"; export SLURM_CONF
slurmctld -f "$SLURM_CONF" -i || skip "slurmctld does not start here"
slurmd -f "$SLURM_CONF" -N "$H" || skip "slurmd does not start here"
i=0
until sinfo -h -o '%T' 2> /dev/null | grep -q idle; do
	i=$((i + 1)); [ $i -le 120 ] || fail "the node is not idle after 60 s: $(sinfo 2>&1)"
	sleep 0.5
done
say "slurmctld and slurmd up on $H (127.0.0.1:$P), $(sinfo -h -o '%c') CPUs"

# an srun job step
got=$(timeout 60 srun -N1 -n1 sh -c 'echo "$SLURM_JOB_ID $SLURMD_NODENAME"') || fail "srun failed"
case "$got" in [0-9]*" $H") say "srun: job $got" ;; *) fail "srun printed '$got'" ;; esac

# the sweep: serial make, then the Slurm job array
V="CURRENTS=30 45 FREQS=20 40 DUR=0.8"
S=examples/experiments/fes-sweep
make -s -f $S/Makefile BIN="$BIN" OUT="$T/serial" CURRENTS="30 45" FREQS="20 40" DUR=0.8 -j1 || fail "serial make"
(cd "$T" && timeout 300 sh "$OLDPWD/$S/slurm.sh" BIN="$BIN" OUT="$T/array" CURRENTS="30 45" FREQS="20 40" DUR=0.8) ||
	fail "slurm.sh ($V)"
n=$(ls "$T/array"/slurm-*_*.log 2> /dev/null | wc -l)
[ "$n" -eq 4 ] || fail "$n task logs, want 4 (one per run)"
for t in 0 1 2 3; do ls "$T/array"/slurm-*_$t.log > /dev/null 2>&1 || fail "no log of array task $t"; done
cmp "$T/serial/summary.tsv" "$T/array/summary.tsv" || fail "the job array's summary differs from the serial one"
rows=$(grep -vc '^#' "$T/array/summary.tsv")
[ "$rows" -eq 4 ] || fail "$rows summary rows, want 4"
say "4 array tasks, summary byte-identical to make -j1 ($rows runs):"
cat "$T/array/summary.tsv"
say "passed"
