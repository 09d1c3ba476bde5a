#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# mk/opensim.sh -- the Python interpreter of a virtual environment with
# OpenSim 4 (PyPI's opensim wheel) under build/venv-opensim, made when
# missing.  tests/mkmodel/opensim.sh loads msk's exported .osim files in
# OpenSim itself with it.  Exit 77 when it cannot be had (no network, no
# python3-venv, no wheel for this platform): that test then skips.
VENV=${MSK_OSIM_VENV:-build/venv-opensim}
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import opensim' 2>/dev/null; then
	echo "mk/opensim.sh: making $VENV with OpenSim (python3 -m venv; pip install opensim)" >&2
	python3 -m venv "$VENV" >&2 || exit 77
	"$VENV/bin/pip" install -q opensim >&2 || exit 77
	"$VENV/bin/python" -c 'import opensim' >&2 || exit 77
fi
echo "$VENV/bin/python"
