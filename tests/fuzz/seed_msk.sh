#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# seed_msk.sh OUTDIR -- seed corpus for fuzz_msk: the compiled default model
# (share/models/default.msk, made by make build), a small imported model
# (tests/data/osim/leg4x.osim through mkmodel -i when MSK_BIN has mkmodel),
# and a two-body model written here.
set -eu
out=$1; mkdir -p "$out"
root=$(cd "$(dirname "$0")/../.." && pwd)
[ -f "$root/share/models/default.msk" ] && cp "$root/share/models/default.msk" "$out/default.msk"
bin=${MSK_BIN:-$root/build/bin}
[ -x "$bin/mkmodel" ] && "$bin/mkmodel" -q -i "$root/tests/data/osim/leg4x.osim" -o "$out/leg4x.msk" || true
cat > "$out/tiny.msk" <<'MSK'
msk-model 1
name tiny
source -
gravity 0 -9.8 0
body a 1 0 0 0 0.1 0.1 0.1 0 0 0
body b 1 0 0 0 0.1 0.1 0.1 0 0 0
coordname qa
joint ja pin ground a 0 0 0 0 0 0 0 0 0 0 0 0
axis 0 0 0 1 qa linear 1 2 1 0
axis 1 1 0 0 - const 1 1 0
axis 2 0 1 0 - const 1 1 0
axis 3 1 0 0 - const 1 1 0
axis 4 0 1 0 - const 1 1 0
axis 5 0 0 1 - const 1 1 0
joint jb weld a b 0 -1 0 0 0 0 0 0 0 0 0 0
axis 0 0 0 1 - const 1 1 0
axis 1 1 0 0 - const 1 1 0
axis 2 0 1 0 - const 1 1 0
axis 3 1 0 0 - const 1 1 0
axis 4 0 1 0 - const 1 1 0
axis 5 0 0 1 - const 1 1 0
coord qa ja rot -1 1 0 0 0 - const 1 1 0
muscle mu mu - 0 100 0.1 0.2 0 0 0 0 10 0.01 0.04 0.01 0.1 0.5 0 1 2 0
point ground 1 0 0 0 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0
point b 0 0 0 0 - 0 0 - const 1 1 0 - const 1 1 0 - const 1 1 0
group g 1 mu
end
MSK
