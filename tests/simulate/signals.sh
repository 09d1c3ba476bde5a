# SPDX-License-Identifier: BSD-2-Clause
# SIGTERM, SIGINT, SIGHUP during a run: the temporary output file
# (out.tsv.tmpXXXXXX) is removed and out.tsv is never made (msk-tables(5):
# no half-written file); the tool dies of the signal.  A background job of
# a script starts with SIGINT ignored: SIGINT is sent through python3, which
# restores its default action, when python3 is there.
. "$TESTDIR/../lib.sh"
sigs="TERM HUP"
command -v python3 > /dev/null 2>&1 && sigs="TERM INT HUP"
fesgen -g hip-flexion -t 30 > fes.tsv || die "fesgen"
for sig in $sigs; do
	rm -f out.tsv out.tsv.tmp*
	# a run of seconds: fesgen's 30 s pattern at the default step
	if [ $sig = INT ]; then
		python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execvp(sys.argv[1], sys.argv[1:])' \
			"$MSK_BIN/simulate" -o out.tsv fes.tsv 2> err.txt &
	else
		simulate -o out.tsv fes.tsv 2> err.txt &
	fi
	pid=$!
	k=0
	# the temporary file appears once the run writes (at most 10 s)
	while ! ls out.tsv.tmp* > /dev/null 2>&1 && [ $k -lt 100 ]; do sleep 0.1; k=$((k + 1)); done
	ls out.tsv.tmp* > /dev/null 2>&1 || { kill -KILL $pid 2>/dev/null; die "SIG$sig: no temporary file after 10 s"; }
	sleep 0.5
	kill -$sig $pid
	wait $pid
	st=$?
	[ $st -gt 128 ] || die "SIG$sig: exit status $st, not death by the signal"
	! ls out.tsv.tmp* > /dev/null 2>&1 || die "SIG$sig: temporary file left behind: $(ls out.tsv.tmp*)"
	[ ! -e out.tsv ] || die "SIG$sig: out.tsv exists after the run was killed"
	pass "SIG$sig after 0.5 s: no out.tsv.tmp*, no out.tsv, exit status $st"
done
exit 0
