# SPDX-License-Identifier: BSD-2-Clause
# The output format follows the -o name by one rule in every tool
# (msk_table_format_for_name): .mot/.sto in any case -> OpenSim storage,
# anything else TSV; a table with text columns refuses an OpenSim name.
. "$TESTDIR/../lib.sh"
sto() { head -1 "$1" | grep -qx msk && grep -qx endheader "$1"; }
momentarm -j knee_angle_r -r 0:10:5 -M bfsh_r -o ma.tsv || die "momentarm tsv"
momentarm -j knee_angle_r -r 0:10:5 -M bfsh_r -o MA.MOT || die "momentarm MA.MOT"
sto MA.MOT || die "momentarm -o MA.MOT: not OpenSim storage: $(head -3 MA.MOT)"
grep -qx 'inDegrees=yes' MA.MOT || die "MA.MOT inDegrees"
[ "$(sed -n '/^endheader$/{n;p;}' MA.MOT)" = "$(printf 'knee_angle_r\tbfsh_r')" ] || die "MA.MOT labels"
[ "$(sed '1,/^endheader$/d' MA.MOT | sed 1d)" = "$(grep -v '^#' ma.tsv)" ] || die "MA.MOT rows = TSV rows"
pass "momentarm -o MA.MOT: OpenSim storage, the TSV's numbers"
expect_fail 2 'TSV only' momentarm -A -M bfsh_r -o all.sto
[ ! -e all.sto ] || die "-A -o all.sto left a file"; pass "no file left"
isometric -j knee_angle_r -g knee-flexion_r -r 0:90:45 -o iso.tsv || die "isometric tsv"
isometric -j knee_angle_r -g knee-flexion_r -r 0:90:45 -o Iso.Sto || die "isometric Iso.Sto"
sto Iso.Sto || die "isometric -o Iso.Sto: not OpenSim"
[ "$(sed '1,/^endheader$/d' Iso.Sto | sed 1d)" = "$(grep -v '^#' iso.tsv)" ] || die "Iso.Sto rows = TSV rows"
pass "isometric -o Iso.Sto: OpenSim storage, the TSV's numbers"
fesgen -g knee-extension_r -t 0.1 -o exc.tsv || die fesgen
fesgen -g knee-extension_r -t 0.1 -o EXC.STO || die "fesgen EXC.STO"
sto EXC.STO || die "fesgen -o EXC.STO: not OpenSim"; pass "fesgen -o EXC.STO: OpenSim storage"
simulate -t 0.02 -o RUN.STO < exc.tsv || die "simulate RUN.STO"
sto RUN.STO || die "simulate -o RUN.STO: not OpenSim (was TSV before the one rule)"
pass "simulate -o RUN.STO: OpenSim storage"
simulate -t 0.02 -o run.tsv < exc.tsv || die "simulate tsv"
head -1 run.tsv | grep -q '^#' || die "run.tsv is TSV"; pass "simulate -o run.tsv: TSV"
expect_fail 2 'TSV only' gaitfit -f normal -o rep.sto ang.tsv
gaitfit -f normal -b band.tsv "$MSK_SHAREDIR/data/gait_normal.tsv" > /dev/null || die "gaitfit -b band.tsv"
gaitfit -f normal -b BAND.MOT "$MSK_SHAREDIR/data/gait_normal.tsv" > /dev/null || die "gaitfit -b BAND.MOT"
sto BAND.MOT || die "gaitfit -b BAND.MOT: not OpenSim"
[ "$(sed '1,/^endheader$/d' BAND.MOT | sed 1d)" = "$(grep -v '^#' band.tsv)" ] || die "BAND.MOT rows = TSV rows"
pass "gaitfit -b BAND.MOT: OpenSim storage, the TSV's numbers"
echo "$N_OK checks"
