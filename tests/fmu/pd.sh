# The README's co-simulation loop (examples/fmu_pd.py): a PD controller at
# 100 Hz on the knee's external torque holds the knee at 30 deg with the
# quadriceps off, settling within 1 deg.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
"$PY" -c "
import sys
from fmpy import read_model_description
sys.exit(0 if any(v.name == 'knee_angle_r.torque' for v in read_model_description(sys.argv[1]).modelVariables) else 1)
" "$MSK_FMU" || skip "the FMU has no external joint torque input yet (knee_angle_r.torque: msk_sim has no torque API on this branch)"
"$PY" "$ROOT/examples/fmu_pd.py" "$MSK_FMU" 3 > pd.txt || die "fmu_pd.py: $(tail -3 pd.txt)"
w=$(awk '/^## largest/ {print $(NF-1)}' pd.txt)
awk -v w="$w" 'BEGIN { exit !(w <= 1) }' || die "knee error $w deg"
pass "PD at 100 Hz holds the knee at 30 deg within $w deg"
