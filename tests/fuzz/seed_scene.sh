#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_scene.sh OUTDIR -- seed corpus of the scene reader (fuzz_scene.c).
# Run without OUTDIR (as tests/run.sh does) it checks the seeds: simulate -G
# reads the good ones and refuses bad.tsv with its line.
set -eu
out=${1:-seeds}
mkdir -p "$out"
h='# kind\tx[m]\ty[m]\tz[m]\tsx[m]\tsy[m]\tsz[m]\trz[deg]\trx[deg]\n'
printf "$h"'floor\t0\t-0.05\t0\t-\t-\t-\t0\t0\n' > "$out/floor.tsv"
printf "$h"'## a step and a ramp\nfloor\t0\t-0.05\t0\t-\t-\t-\t5\t0\nbox\t0.6\t0\t0\t0.4\t0.1\t1\t0\t0\nbox\t1.5\t-0.05\t0\t1\t0.1\t1\t10\t0\n' > "$out/steps.tsv"
printf "$h"'floor\t0\t-0.05\t0\t-\t-\t-\t0\t0\nbox\t0.5\t0\t0.5\t0.2\t0.05\t0.2\t0\t45\n' > "$out/box.tsv"
printf "$h"'box\t1\t0.05\t0\t0.4\t0\t1\t0\t0\n' > "$out/bad.tsv"
[ $# -gt 0 ] && exit 0
set +e
. "$TESTDIR/../lib.sh"
printf '# time[s]\tpsoas_r.excitation\n0\t0\n0.01\t0\n' > zero.tsv
for f in floor steps box; do
	simulate -z -F -G "$out/$f.tsv" -t 0.01 -s time zero.tsv > /dev/null || die "seed $f.tsv refused"
	pass "seed $f.tsv read by simulate -G"
done
expect_fail 1 "bad.tsv:2:6: box size sy must be > 0" simulate -z -F -G "$out/bad.tsv" zero.tsv
