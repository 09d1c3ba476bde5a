# SPDX-License-Identifier: BSD-2-Clause
# subject01.inc -- sourced by the report steps on OpenSim's subject01 walk1
# (40-invdyn.sh; 45-walk.sh can use it too): not a step itself (report.sh
# runs the *.sh files only).
#
# report_subject01 DIR TITLE: B and S (MSK_BIN, MSK_SHAREDIR, required), O=DIR
# (made), ref (../shared's reference/opensim), the step's heading "== TITLE,
# DIR/ =="; ends the step (exit 0) with a note when ../shared lacks the trial
# (its IK motion and ground reactions).
report_subject01() {
	B=${MSK_BIN:?}
	S=${MSK_SHAREDIR:?}
	O=$1
	ref=$(cd "$(dirname "$0")/../../.." && pwd)/shared/reference/opensim
	mkdir -p "$O"
	echo "== $2, $O/ =="
	if [ ! -f "$ref/subject01_walk1_ik.mot" ] || [ ! -f "$ref/gait2392_pipeline/subject01_walk1_grf.xml" ]; then
		echo "  (no ../shared/reference/opensim here: skipped)"
		exit 0
	fi
}
