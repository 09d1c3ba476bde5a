# SPDX-License-Identifier: BSD-2-Clause
# The fitted paths of simulate -f are built once per model and then read
# from the cache ($XDG_CACHE_HOME/msk): a cold and a warm run give the same
# table; a damaged cache file is rebuilt (and says so with -v); two cold runs
# at once both succeed with the same output.
. "$TESTDIR/../lib.sh"
export XDG_CACHE_HOME=$PWD/cache
fesgen -g hip-flexion -t 0.3 > in.tsv
simulate -f -v in.tsv > cold.tsv 2> err1.txt || die "cold run: $(cat err1.txt)"
grep -q 'fitted paths built and cached' err1.txt || die "cold run: $(cat err1.txt)"
n=$(ls cache/msk | grep -c '^surr-.*\.bin$')
[ "$n" -eq 1 ] || die "one cache file expected, found $n"; pass "cold run builds and stores the fit"
simulate -f -v in.tsv > warm.tsv 2> err2.txt || die "warm run: $(cat err2.txt)"
grep -q 'fitted paths loaded from the cache' err2.txt || die "warm run: $(cat err2.txt)"
same_data cold.tsv warm.tsv || die "cold and warm runs differ"; pass "warm run loads it: the same table as the cold run"
f=cache/msk/$(ls cache/msk | grep '^surr-')
sz=$(wc -c < "$f")
dd if=/dev/zero of="$f" bs=1 count=64 seek=$((sz / 2)) conv=notrunc 2> /dev/null
simulate -f -v in.tsv > dmg.tsv 2> err3.txt || die "damaged cache: $(cat err3.txt)"
grep -q 'damaged or stale' err3.txt || die "damaged cache not noticed: $(cat err3.txt)"
same_data cold.tsv dmg.tsv || die "output after a damaged cache differs"; pass "a damaged cache file is rebuilt: same table"
simulate -f -v in.tsv > /dev/null 2> err4.txt; grep -q 'loaded from the cache' err4.txt || die "the rebuilt file does not load: $(cat err4.txt)"
pass "the rebuilt file loads"
head -c 100 "$f" > t && mv t "$f"
simulate -f in.tsv > tr.tsv && same_data cold.tsv tr.tsv || die "truncated cache"; pass "a truncated cache file is rebuilt"
# two cold runs at once
export XDG_CACHE_HOME=$PWD/cache2
simulate -f in.tsv > p1.tsv 2> e1.txt & a=$!
simulate -f in.tsv > p2.tsv 2> e2.txt & b=$!
wait $a || die "parallel run 1: $(cat e1.txt)"; wait $b || die "parallel run 2: $(cat e2.txt)"
same_data p1.tsv cold.tsv && same_data p2.tsv cold.tsv || die "parallel cold runs differ"
[ "$(ls -A cache2/msk | wc -l)" -eq 1 ] || die "parallel builds left $(ls -A cache2/msk)"
pass "two cold runs at once: both succeed, same table, one cache file"
# no usable cache folder: still runs
XDG_CACHE_HOME=$PWD/in.tsv HOME=/nonexistent simulate -f -v in.tsv > nc.tsv 2> e5.txt || die "no cache folder: $(cat e5.txt)"
grep -q 'built (no cache folder)' e5.txt && same_data nc.tsv cold.tsv || die "no cache folder: $(cat e5.txt)"
pass "no usable cache folder: built, same table"
