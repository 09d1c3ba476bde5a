# SPDX-License-Identifier: BSD-2-Clause
# FMPy's validation of the FMU (model description against the schema and
# FMPy's rules) and its modelDescription.xml against the model.
. "$TESTDIR/../lib.sh"
. "$TESTDIR/setup.inc"
"$PY" - <<'PY' || die "validation"
import os, sys
from fmpy.validation import validate_fmu
from fmpy import read_model_description
fmu = os.environ["MSK_FMU"]
problems = validate_fmu(fmu)
if problems:
    sys.exit("FAIL: fmpy validate: " + "; ".join(map(str, problems)))
print("ok - fmpy validate_fmu: no problems")
md = read_model_description(fmu)
cs = md.coSimulation
assert cs.modelIdentifier == "msk" and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate, "co-simulation flags"
v = {x.name: x for x in md.modelVariables}
# the default model: 2 x 5 + ... coordinates, its muscles and Table 7 groups
need = ["hip_flexion_r", "hip_flexion_r.speed", "knee_angle_r", "knee_angle_r.speed",
        "bflh_r.excitation", "bflh_r.activation", "bflh_r.fibre_length", "bflh_r.tendon_force",
        "bflh_r.F0_scale", "hip_flexion_r.start", "step", "fast", "free_pelvis", "passive",
        "knee_angle_r.torque", "ankle_angle_l.torque", "knee_angle_r.locked", "contact", "floor_height", "floor_rz", "floor_rx",
        "r_ground_force_vy", "l_ground_force_pz", "r_ground_torque_y"]
missing = [n for n in need if n not in v]
if missing:
    sys.exit("FAIL: variables missing: %s" % missing)
groups = [n for n in v if n.endswith(".excitation") and v[n].causality == "input" and "-" in n]
if not groups:
    sys.exit("FAIL: no Table 7 group inputs")
ligs = [n for n in v if n.endswith(".force") and v[n].causality == "output"]
if not ligs:
    sys.exit("FAIL: no ligament force outputs")
# torque inputs exactly on the coordinates that take one: not the locked
# lumbar joint, not the patella's coupled coordinates
tq = sorted(n[:-7] for n in v if n.endswith(".torque"))
if any(n.startswith("lumbar") or n.startswith("patellofemoral") for n in tq) or len(tq) != 14:
    sys.exit("FAIL: torque inputs on %s" % tq)
if v["knee_angle_r.torque"].causality != "input" or v["r_ground_force_vy"].causality != "output" or v["contact"].causality != "parameter":
    sys.exit("FAIL: causalities of the torque, ground reaction and contact variables")
for n in ("hip_flexion_r", "bflh_r.tendon_force"):
    assert v[n].causality == "output", n
assert v["bflh_r.excitation"].causality == "input" and v["step"].causality == "parameter"
outs = [x for x in md.modelVariables if x.causality == "output"]
assert len(md.outputs) == len(outs), "ModelStructure lists every output"
print("ok - %d variables: %d inputs (%d groups), %d outputs (%d ligament forces)"
      % (len(v), sum(x.causality == "input" for x in md.modelVariables), len(groups), len(outs), len(ligs)))
PY
pass "FMPy validation and variables"
# the shared object exports the FMI functions only and needs system libraries only
SO=$(mktemp -d)/x; mkdir -p "$SO" && (cd "$SO" && "$PY" -c "import zipfile,sys; zipfile.ZipFile(sys.argv[1]).extractall('.')" "$MSK_FMU")
# (the FMI 2.0 and the FMI 3.0 functions: msk3.fmu carries the same msk.so)
n=$(nm -D --defined-only "$SO/binaries/linux64/msk.so" | awk '$2 == "T" || $2 == "D" || $2 == "B" {print $3}' | grep -vc '^fmi[23]')
[ "$n" -eq 0 ] || die "msk.so exports $n symbols besides fmi2*, fmi3*: $(nm -D --defined-only "$SO/binaries/linux64/msk.so" | grep -v ' fmi[23]' | head -5)"
n2=$(nm -D --defined-only "$SO/binaries/linux64/msk.so" | grep -c ' T fmi2')
n3=$(nm -D --defined-only "$SO/binaries/linux64/msk.so" | grep -c ' T fmi3')
# every function of the FMI 2.0 co-simulation interface (34), of FMI 3.0 (75)
[ "$n2" -eq 34 ] && [ "$n3" -eq 75 ] || die "msk.so exports $n2 fmi2* and $n3 fmi3* functions, want 34 and 75"
pass "msk.so exports only fmi2* and fmi3* symbols ($n2 and $n3 functions)"
ldd "$SO/binaries/linux64/msk.so" | grep -q 'not found' && die "msk.so: missing libraries: $(ldd "$SO/binaries/linux64/msk.so")"
pass "msk.so's libraries are all found"
rm -rf "$(dirname "$SO")"
