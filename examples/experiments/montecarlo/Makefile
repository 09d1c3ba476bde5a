# SPDX-License-Identifier: BSD-2-Clause
# A Monte Carlo study of Table 4's uncertainty as a Makefile: one model per
# seed with every muscle's F0, lopt and lts perturbed by the relative SDs SD
# (mkmodel -P SD -S SEED: reproducible, mkmodel(1)), each run through
# isometric (Table 9's knee flexion peak: hip at 70 deg, knee 0..120 deg) and
# simulate (Fig. 15: FES of the hip flexors, 1 s, pelvis fixed); the spread
# of the peaks over the seeds (n, mean, SD, min, max, beside the
# unperturbed model's value) in out/summary.tsv, every run's figures in
# out/runs.tsv.
#
#   make -C examples/experiments/montecarlo -j4
#   make -f .../montecarlo/Makefile SEEDS="$(seq 1 100)" SD=0.05:0.1:0.02 OUT=mc
#
# Correct under make -j: every target lists its inputs, outputs are written
# through a temporary file and renamed (the tools' -o, $@.tmp + mv here),
# .DELETE_ON_ERROR drops a failed target, and the tables list the seeds in
# the order of SEEDS, so the bytes do not depend on -j.

HERE := $(dir $(lastword $(MAKEFILE_LIST)))
BIN ?= $(abspath $(HERE)../../../build/bin)
OUT ?= out
SEEDS ?= 1 2 3 4 5 6 7 8 9 10
SD ?= 0.1:0.1:0.1
MODEL ?= default
DUR ?= 1
ISO_STEP ?= 1
AWK ?= awk
PEAK := $(HERE)../peak.awk
STATS := $(HERE)../stats.awk

.DELETE_ON_ERROR:
.SUFFIXES:
.PHONY: all list clean

KEYS := nominal $(SEEDS)
ROWS := $(KEYS:%=$(OUT)/row_%.tsv)

all: $(OUT)/summary.tsv

list:
	@for k in $(KEYS); do echo "$(OUT)/row_$$k.tsv"; done

$(OUT):
	mkdir -p $@

$(OUT)/model_nominal.msk: $(BIN)/mkmodel $(HERE)Makefile | $(OUT)
	$(BIN)/mkmodel -q -o $@ $(MODEL)

$(OUT)/model_%.msk: $(BIN)/mkmodel $(HERE)Makefile | $(OUT)
	$(BIN)/mkmodel -q -P $(SD) -S $* -o $@ $(MODEL)

# Fig. 15's excitation: the same for every model (-S: the stimulated muscles)
$(OUT)/fes.tsv: $(BIN)/fesgen $(HERE)Makefile | $(OUT)
	$(BIN)/fesgen -g hip-flexion -t $(DUR) -S -o $@

$(OUT)/fig15_%.tsv: $(OUT)/model_%.msk $(OUT)/fes.tsv $(BIN)/simulate
	$(BIN)/simulate -q -m $(OUT)/model_$*.msk -z -s time,hip_flexion_r -o $@ $(OUT)/fes.tsv

$(OUT)/iso_%.tsv: $(OUT)/model_%.msk $(BIN)/isometric $(HERE)Makefile
	$(BIN)/isometric -m $(OUT)/model_$*.msk -g knee-flexion -r 0:120:$(ISO_STEP) -p hip_flexion_r=70 -o $@

# one row: key, knee flexion peak moment and its angle, Fig. 15 peak and its time
$(OUT)/row_%.tsv: $(OUT)/iso_%.tsv $(OUT)/fig15_%.tsv $(PEAK)
	{ printf '%s\t' $*; \
	  $(AWK) -v col=moment -f $(PEAK) $(OUT)/iso_$*.tsv | tr '\n' '\t'; \
	  $(AWK) -v col=hip_flexion_r -f $(PEAK) $(OUT)/fig15_$*.tsv; } > $@.tmp
	test "$$($(AWK) -F'\t' 'END { print NR, NF }' $@.tmp)" = "1 5" && mv $@.tmp $@

$(OUT)/runs.tsv: $(ROWS) $(HERE)Makefile
	{ echo "## Monte Carlo: mkmodel -P $(SD) -S SEED $(MODEL); isometric -g knee-flexion -r 0:120:$(ISO_STEP) -p hip_flexion_r=70; fesgen -g hip-flexion -t $(DUR) -S | simulate -z"; \
	  printf '# seed\tknee_flexion_peak[N*m]\tknee_flexion_peak_angle[deg]\tfig15_peak_hip_flexion[deg]\tfig15_peak_time[s]\n'; \
	  cat $(ROWS); } > $@.tmp
	mv $@.tmp $@

$(OUT)/summary.tsv: $(OUT)/runs.tsv $(STATS)
	{ echo "## Monte Carlo over seeds $(SEEDS), SD $(SD) (mkmodel -P -S); nominal: the unperturbed model"; \
	  $(AWK) -f $(STATS) $(OUT)/runs.tsv; } > $@.tmp
	test "$$(grep -c -v '^#' $@.tmp)" = 4 && mv $@.tmp $@

clean:
	rm -rf $(OUT)
