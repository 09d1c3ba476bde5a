#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_osim_export.sh OUTDIR -- seed corpus for fuzz_osim_export: the
# importer's seeds (tests/data/osim models, a minimal document).
set -eu
sh "$(dirname "$0")/seed_osim.sh" "$1"
