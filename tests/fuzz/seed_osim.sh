#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_osim.sh OUTDIR -- seed corpus for fuzz_osim: the OpenSim test models
# in tests/data/osim (2.x and 4.x formats) and a minimal document.
set -eu
out=$1; mkdir -p "$out"
root=$(cd "$(dirname "$0")/../.." && pwd)
cp "$root"/tests/data/osim/*.osim "$out/"
printf '<?xml version="1.0"?>\n<OpenSimDocument Version="40000"><Model name="m"><Ground name="ground"/></Model></OpenSimDocument>\n' > "$out/min.osim"
