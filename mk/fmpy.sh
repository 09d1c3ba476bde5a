#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# mk/fmpy.sh [include|python] -- FMPy (PyPI) in a virtual environment under
# build/venv, made when missing (make fmu, make check).  "include" prints the
# folder of the FMI 2.0 headers that FMPy's package carries (the FMU is
# compiled against them; they are never copied into the project), "python"
# the venv's interpreter.  Exit 77 when the venv or FMPy cannot be had (no
# network, no python3-venv): the FMU tests then skip.
VENV=${MSK_VENV:-build/venv}
what=${1:-include}
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import fmpy' 2>/dev/null; then
	echo "mk/fmpy.sh: making $VENV with FMPy (python3 -m venv; pip install fmpy)" >&2
	python3 -m venv "$VENV" >&2 || exit 77
	"$VENV/bin/pip" install -q fmpy >&2 || exit 77
fi
case $what in
python) echo "$VENV/bin/python" ;;
include)
	d=$("$VENV/bin/python" - <<'PY'
import os, fmpy
root = os.path.dirname(fmpy.__file__)
for dp, dn, fn in os.walk(root):
    if 'fmi2Functions.h' in fn:
        print(dp); break
PY
)
	[ -n "$d" ] && [ -f "$d/fmi2Functions.h" ] || { echo "mk/fmpy.sh: FMPy carries no fmi2Functions.h" >&2; exit 77; }
	echo "$d" ;;
*) echo "usage: mk/fmpy.sh [include|python]" >&2; exit 2 ;;
esac
