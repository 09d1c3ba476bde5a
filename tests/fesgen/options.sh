# SPDX-License-Identifier: BSD-2-Clause
# The letters fesgen gave up for msk's common meanings (-p posture, -q quiet,
# -c LCM channel): -P PERIOD, -b US (pulse width), -n N (cycles); the old
# spellings still give the same table, byte for byte, with a note on stderr
# naming the new letter; -q silences the notes and changes no data.
. "$TESTDIR/../lib.sh"
strip() { grep -v '^## fesgen .*# msk' "$1"; }   # the provenance line names the options
fesgen -g hip-flexion -P 1 -t 1.2 -d 0.05 -S > new_p.tsv 2> new_p.err || die "-P 1"
fesgen -g hip-flexion -p 1 -t 1.2 -d 0.05 -S > old_p.tsv 2> old_p.err || die "-p 1"
[ "$(strip new_p.tsv)" = "$(strip old_p.tsv)" ] || die "-p 1 and -P 1 differ"; pass "-p 1 (old) = -P 1"
grep -q "note: -p PERIOD is deprecated.*use -P PERIOD" old_p.err || die "no note for -p: $(cat old_p.err)"
[ ! -s new_p.err ] || die "-P printed: $(cat new_p.err)"; pass "-p: a note naming -P; -P: none"
# the period is used: with -P 1 the train is off from 0.5 s on (duty 0.5), back on at 1 s
near "$(awk -F'\t' '!/^#/ && $1 == 0.6 { print $2 }' new_p.tsv)" 0 0 "-P 1: off at 0.6 s"
near "$(awk -F'\t' '!/^#/ && $1 == 1.1 { print $2 }' new_p.tsv)" 1 0 "-P 1: on again at 1.1 s"
fesgen -g hip-flexion -i 40 -f 30 -b 150 -t 0.1 -d 0.05 -S > new_b.tsv 2> new_b.err || die "-b 150"
fesgen -g hip-flexion -i 40 -f 30 -q 150 -t 0.1 -d 0.05 -S > old_b.tsv 2> old_b.err || die "-q 150 (old)"
fesgen -g hip-flexion -i 40 -f 30 -t 0.1 -d 0.05 -S > def_b.tsv || die "default pulse width"
[ "$(strip new_b.tsv)" = "$(strip old_b.tsv)" ] || die "-q 150 and -b 150 differ"; pass "-q 150 (old) = -b 150"
grep -q "note: -q US is deprecated.*use -b US" old_b.err || die "no note for -q US: $(cat old_b.err)"; pass "-q US: a note naming -b"
# a shorter pulse carries less charge: lower recruitment than the 300 us default
a=$(awk -F'\t' '!/^#/ { print $2; exit }' new_b.tsv); b=$(awk -F'\t' '!/^#/ { print $2; exit }' def_b.tsv)
awk -v a="$a" -v b="$b" 'BEGIN { exit !(a < b && a >= 0) }' || die "-b 150 gives $a, 300 us $b"; pass "-b 150: excitation $a < $b at 300 us"
fesgen -G normal -n 2 -d 0.1 -M soleus > new_n.tsv 2> new_n.err || die "-n 2"
fesgen -G normal -c 2 -d 0.1 -M soleus > old_n.tsv 2> old_n.err || die "-c 2 (old)"
[ "$(strip new_n.tsv)" = "$(strip old_n.tsv)" ] || die "-c 2 and -n 2 differ"; pass "-c 2 (old) = -n 2"
near "$(col new_n.tsv time | tail -1)" 2.4 1e-9 "-n 2: two 1.234 s cycles end at 2.4 s (0.1 s rows)"
grep -q "note: -c N is deprecated.*use -n N" old_n.err || die "no note for -c: $(cat old_n.err)"; pass "-c N: a note naming -n"
# -q: quiet, no data change
fesgen -q -G normal -c 2 -d 0.1 -M soleus > q.tsv 2> q.err || die "-q -c 2"
[ ! -s q.err ] || die "-q printed: $(cat q.err)"
[ "$(strip q.tsv)" = "$(strip new_n.tsv)" ] || die "-q changed the data"; pass "-q: no notes, the same table"
expect_fail 2 "usage:" fesgen -q -g hip-flexion x
expect_fail 2 "-b: bad number 'x'" fesgen -g hip-flexion -i 30 -b x
expect_fail 2 "-n: need a whole number of cycles >= 1, found '0'" fesgen -G normal -n 0
