# setup.inc -- sourced by tests/fmu/*.sh after lib.sh: the FMU of the plain
# build and FMPy's python (mk/fmpy.sh), or a clean skip.
ROOT=$(cd "$TESTDIR/../.." && pwd)
[ "${MSK_SAN:-0}" = 1 ] && skip "the FMU is a shared object loaded by Python: tested in the plain build's pass"
MSK_FMU=${MSK_FMU:-$ROOT/build/fmu/msk.fmu}; export MSK_FMU
[ -f "$MSK_FMU" ] || skip "no $MSK_FMU (make fmu: needs FMPy from PyPI)"
PY=$(cd "$ROOT" && MSK_VENV=$ROOT/build/venv sh mk/fmpy.sh python) || skip "FMPy cannot be installed (pip install fmpy failed)"
PYTHONPATH=$TESTDIR${PYTHONPATH:+:$PYTHONPATH}; export PYTHONPATH
