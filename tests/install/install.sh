# SPDX-License-Identifier: BSD-2-Clause
# make install into a temporary DESTDIR and PREFIX, then build examples/*.c
# against the installed tree with `pkg-config --cflags --libs msk` only and
# run them: the shared library (with its soname) finds its data relative to
# where it is installed, also after the tree is moved; the installed tools
# do too; headers under include/msk/ with the LCM types; man pages; no
# dependency step in make install.
. "$TESTDIR/../lib.sh"
[ "${MSK_SAN:-0}" = 1 ] && skip "install is tested in the plain build (the sanitizer build's library needs the sanitizer runtime)"
command -v pkg-config > /dev/null || skip "no pkg-config"
ROOT=$(cd "$TESTDIR/../.." && pwd)
BUILD=$(cd "$MSK_BIN/.." && pwd)
D=$PWD/dest
P=/opt/msk-test
make -s -C "$ROOT" install BUILD="$BUILD" DESTDIR="$D" PREFIX="$P" > make.log 2>&1 || die "make install: $(tail -5 make.log)"
grep -q 'deps\|apt-get' make.log && die "make install ran the dependency step: $(cat make.log)"
pass "make install DESTDIR PREFIX (no dependency step)"
I=$D$P
for f in lib/libmsk.a lib/libmsk.so lib/libmsk.so.0 lib/pkgconfig/msk.pc include/msk/msk.h include/msk/msk_sim.h \
         include/msk/msk_state_t.h include/msk/msk_excitation_t.h share/msk/lcm/msk_state_t.lcm share/msk/models/default.msk \
         share/msk/models/README share/msk/data/gait_normal.tsv share/man/man1/simulate.1 share/man/man5/msk-tables.5 bin/simulate; do
	[ -e "$I/$f" ] || die "not installed: $f"
done
pass "installed: static and shared library, pc file, headers under include/msk (LCM types too), data, LCM definitions, man pages, tools"
so=$(readelf -d "$I/lib/libmsk.so" 2> /dev/null | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
[ "$so" = libmsk.so.0 ] || die "soname: '$so'"
[ "$(readlink "$I/lib/libmsk.so.0")" = "libmsk.so.0.1.0" ] || die "libmsk.so.0 -> $(readlink "$I/lib/libmsk.so.0")"
pass "soname libmsk.so.0"
# a second install, to a plain PREFIX, to build against with pkg-config only
P2=$PWD/prefix
make -s -C "$ROOT" install BUILD="$BUILD" PREFIX="$P2" > make2.log 2>&1 || die "make install PREFIX=$P2: $(tail -5 make2.log)"
export PKG_CONFIG_PATH="$P2/lib/pkgconfig"
pkg-config --exists msk || die "pkg-config does not find msk"
[ "$(pkg-config --modversion msk)" = 0.1.0 ] || die "version $(pkg-config --modversion msk)"
flags=$(pkg-config --cflags --libs msk) || die "pkg-config --cflags --libs msk"
pass "pkg-config msk: $flags"
I=$P2
unset MSK_SHAREDIR
for c in "$ROOT"/examples/*.c; do
	n=$(basename "$c" .c)
	cc -std=c11 -Wall -Wextra -Werror "$c" $flags -o "$n" 2> cc.txt || die "$n: does not build with pkg-config only: $(cat cc.txt)"
	LD_LIBRARY_PATH="$I/lib" ldd "./$n" | grep -q "libmsk.so.0 => $I/lib/libmsk.so.0" || die "$n does not use the installed shared library"
	LD_LIBRARY_PATH="$I/lib" "./$n" > "$n.out" 2> err.txt || die "$n fails: $(cat err.txt)"
done
pass "examples/*.c build against the installed tree with pkg-config only and run on its shared library"
# what they print, against the tools and closed forms
MSK_SHAREDIR=$ROOT/share "$MSK_BIN/momentarm" -S -j knee_angle_r -r 0:120:30 -M bflh_r > ma.tsv || die "momentarm"
grep -v '^#' ma.tsv > ma.dat; grep -v '^#' moment_arm.out > ex.dat
# the same length function; the moment arm by the same definition with
# another difference step (momentarm 1e-4 rad, msk_path_moment_arm 1e-3 rad:
# they differ by up to 1.2e-4 cm on bflh_r at 0 and 120 deg)
paste ex.dat ma.dat | awk -F'\t' '{ l = $2 - $6; r = $3 - $5; if (l < 0) l = -l; if (r < 0) r = -r
	if ($1 != $4 || l > 1e-9 || r > 1e-3) bad = 1; n++ } END { exit bad || n != 5 }' ||
	die "moment_arm example vs momentarm -S: $(paste ex.dat ma.dat)"
pass "moment_arm = momentarm -S -j knee_angle_r -r 0:120:30 -M bflh_r (length 1e-9 cm, moment arm 1e-3 cm)"
grep -q '^t=0.125 hip_flexion_r=0.5 knee_angle_r=0.25 speed -2 psoas_r a=0.75 F=321.5 ' lcm_state.out || die "lcm_state: $(cat lcm_state.out)"
pass "lcm_state: the installed LCM type encodes and decodes"
h=$(awk -F'\t' '$1 == 0.5 { print $2 }' hip_flexion.out)
MSK_SHAREDIR=$ROOT/share "$MSK_BIN/fesgen" -g hip-flexion -t 0.6 -d 0.004 > hf.tsv || die "fesgen -g hip-flexion"
awk -F'\t' '/^# / { for (i = 2; i <= NF; i++) if ($i !~ /^(addbrev|addlong|glmed1|iliacus|pect|psoas|recfem|sart|tfl)_r\.excitation/) z[i] = 1; next }
	/^#/ { next } $1 < 0.6 { for (i = 2; i <= NF; i++) if ((i in z) ? $i != 0 : $i != 1) bad = 1 } END { exit bad }' hf.tsv ||
	die "fesgen -g hip-flexion: not the group at full excitation"
MSK_SHAREDIR=$ROOT/share "$MSK_BIN/simulate" -f -t 0.5 -d 0.1 -s time,hip_flexion_r hf.tsv > sim.tsv || die "simulate -f"
near "$h" "$(col sim.tsv hip_flexion_r | tail -1)" 1e-6 "hip_flexion example at 0.5 s = fesgen -g hip-flexion | simulate -f (deg)"
# the DESTDIR tree is an installed tree away from its PREFIX (/opt/msk-test
# does not exist): the shared library and the tools find share/msk beside
# their lib/ and bin/
[ ! -e "$P" ] || skip "$P exists on this machine"
M=$D$P
LD_LIBRARY_PATH="$M/lib" ldd ./moment_arm | grep -q "libmsk.so.0 => $M/lib/libmsk.so.0" || die "not on the DESTDIR library"
LD_LIBRARY_PATH="$M/lib" ./moment_arm > moved.out 2> err.txt || die "DESTDIR tree: $(cat err.txt)"
cmp -s moved.out moment_arm.out || die "DESTDIR tree: other numbers"
mv "$D/opt" "$D/moved"
M=$D/moved/msk-test
LD_LIBRARY_PATH="$M/lib" ./moment_arm > moved2.out 2> err.txt && cmp -s moved2.out moment_arm.out || die "moved tree: $(cat err.txt)"
pass "an installed tree away from its PREFIX, and moved: the shared library finds share/msk beside its lib/"
"$M/bin/mkmodel" -s -n default > s.tsv 2> err.txt || die "installed mkmodel, moved: $(cat err.txt)"
grep -q "^## source	$M/share/msk/models/default" s.tsv || die "installed mkmodel: $(grep '## source' s.tsv)"
pass "the installed tools find share/msk beside their bin/"
