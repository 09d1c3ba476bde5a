# SPDX-License-Identifier: BSD-2-Clause
# An FES parameter sweep as a Makefile: pulse current x pulse frequency of
# the stimulation of a muscle group (fesgen -i -f, through the FES
# recruitment model), each run simulated (the paper's Fig. 15 set-up:
# pelvis fixed, 1 s), and the peak hip flexion with its time gathered into
# one table, out/summary.tsv.
#
#   make -C examples/experiments/fes-sweep -j4          # from the source tree
#   make -f .../fes-sweep/Makefile BIN=/usr/local/bin OUT=sweep CURRENTS="20 30 40"
#   make ... list                                       # the run targets, one a line
#   make ... outdir                                     # where they go
#
# One target per file; every target has its inputs (tables, the tools, this
# Makefile, peak.awk) as prerequisites, so `make -j N` runs the independent
# runs at once and a changed input re-runs only what depends on it.  Every
# output appears whole or not at all: the tools write through a temporary
# file and rename (-o), the rules here through $@.tmp (one name per target)
# and mv; .DELETE_ON_ERROR removes a target whose rule failed.  The summary
# lists the runs in the order of CURRENTS and FREQS, whatever order they
# ran in, so `make -j4` and `make -j1` write the same bytes.  parallel.sh
# and slurm.sh run the same targets with GNU parallel and a Slurm job array.

HERE := $(dir $(lastword $(MAKEFILE_LIST)))
BIN ?= $(abspath $(HERE)../../../build/bin)
OUT ?= out
CURRENTS ?= 25 35 50
FREQS ?= 15 25 40
GROUP ?= hip-flexion
COORD ?= hip_flexion_r
DUR ?= 1
AWK ?= awk
PEAK := $(HERE)../peak.awk

.DELETE_ON_ERROR:
.SUFFIXES:
.PHONY: all list outdir clean

STEMS := $(foreach i,$(CURRENTS),$(foreach f,$(FREQS),$(i)mA_$(f)Hz))
PEAKS := $(STEMS:%=$(OUT)/peak_%.tsv)
# the stem's current and frequency: 35mA_25Hz -> 35, 25
cur = $(patsubst %mA,%,$(word 1,$(subst _, ,$*)))
frq = $(patsubst %Hz,%,$(word 2,$(subst _, ,$*)))

all: $(OUT)/summary.tsv

list:
	@for s in $(STEMS); do echo "$(OUT)/peak_$$s.tsv"; done

outdir:
	@echo "$(abspath $(OUT))"

$(OUT):
	mkdir -p $@

# the excitation of the stimulated muscles (-S; simulate -z zeroes the rest)
$(OUT)/fes_%.tsv: $(BIN)/fesgen $(HERE)Makefile | $(OUT)
	$(BIN)/fesgen -g $(GROUP) -i $(cur) -f $(frq) -t $(DUR) -S -o $@

$(OUT)/run_%.tsv: $(OUT)/fes_%.tsv $(BIN)/simulate $(HERE)Makefile
	$(BIN)/simulate -q -z -s time,$(COORD) -o $@ $<

# one summary row: current, frequency, peak, time of the peak
$(OUT)/peak_%.tsv: $(OUT)/run_%.tsv $(PEAK)
	$(AWK) -v col=$(COORD) -f $(PEAK) $< | $(AWK) -v i=$(cur) -v f=$(frq) -v OFS='\t' '{ print i, f, $$0 }' > $@.tmp
	test -s $@.tmp && mv $@.tmp $@

$(OUT)/summary.tsv: $(PEAKS) $(HERE)Makefile
	{ echo "## FES sweep: fesgen -g $(GROUP) -i CURRENT -f FREQUENCY -t $(DUR) -S | simulate -z; peak of $(COORD)"; \
	  printf '# current[mA]\tfrequency[Hz]\tpeak_$(COORD)[deg]\ttime_to_peak[s]\n'; \
	  cat $(PEAKS); } > $@.tmp
	mv $@.tmp $@

clean:
	rm -rf $(OUT)
