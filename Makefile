# SPDX-License-Identifier: BSD-2-Clause
# msk -- muscle-driven simulation of the human lower limb.
#   make            build lib + tools (installs missing Debian packages first)
#   make check      build, then run every test, then again under ASan+UBSan
#   make report     build, then run the main job on the default model
#   make bench      benchmarks (bench/)
#   make fuzz       fuzz every tests/fuzz/fuzz_*.c harness FUZZ_TIME s (600) each
#   make install PREFIX=/usr/local DESTDIR=
#   make clean
PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
SAN     ?= 0
CC      ?= cc
CXX     ?= c++

# libccd is not in the link: ODE links it itself for its convex pairs, and msk
# calls none of its functions (sphere-box is ODE's own collider; README)
PKGS    := ode nlopt lcm libxml-2.0 eigen3
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs ode nlopt lcm libxml-2.0 2>/dev/null)

OPT     ?= -O2
ifeq ($(SAN),1)
# float-cast-overflow: GCC's -fsanitize=undefined leaves it out
OPT     := -O1 -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer \
           -fno-sanitize-recover=undefined,float-cast-overflow
endif
# the library for the fuzz harnesses (clang; see "fuzzing" below)
ifeq ($(FUZZ),1)
OPT     := -O1 -g -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-omit-frame-pointer \
           -fno-sanitize-recover=undefined,float-cast-overflow
endif
CPPFLAGS += -Ilib -I$(BUILD)/gen -I/usr/include/suitesparse -D_POSIX_C_SOURCE=200809L \
            -DMSK_DEFAULT_SHAREDIR='"$(PREFIX)/share/msk"'
CFLAGS  ?= -g
CFLAGS  += -std=c11 -Wall -Wextra $(OPT) $(PKG_CFLAGS)
CXXFLAGS ?= -g
CXXFLAGS += -std=c++14 -Wall -Wextra $(OPT) $(PKG_CFLAGS)
LDFLAGS += $(OPT)
LDLIBS  += $(PKG_LIBS) -lcholmod -lsuitesparseconfig -lstdc++ -lm
# the viewer's live server (lib/view_srv.c)
LDLIBS  += $(shell pkg-config --libs libmicrohttpd 2>/dev/null)
# the viewer's page: path points deflated (lib/view.c)
LDLIBS  += $(shell pkg-config --libs zlib 2>/dev/null)

LIB_C   := $(sort $(wildcard lib/*.c))
LIB_CC  := $(sort $(wildcard lib/*.cc))
LCM_DEFS := $(sort $(wildcard share/lcm/*.lcm))
LCM_H   := $(LCM_DEFS:share/lcm/%.lcm=$(BUILD)/gen/%.h)
LCM_OBJ := $(LCM_DEFS:share/lcm/%.lcm=$(BUILD)/gen/%.o)
LIB_OBJ := $(LIB_C:%.c=$(BUILD)/%.o) $(LIB_CC:%.cc=$(BUILD)/%.o) $(LCM_OBJ)
LIB_A   := $(BUILD)/libmsk.a
# the shared library: soname libmsk.so.$(SO_MAJOR), file libmsk.so.$(SO_VERSION)
SO_MAJOR   := 0
SO_VERSION := 0.1.0
LIB_SO  := $(BUILD)/libmsk.so.$(SO_VERSION)
TOOLS   := $(patsubst tools/%.c,%,$(sort $(wildcard tools/*.c)))
BINS    := $(TOOLS:%=$(BUILD)/bin/%)
UNIT    := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(sort $(wildcard tests/unit/test_*.c)))
BENCHES := $(patsubst bench/%.c,$(BUILD)/bench/%,$(sort $(wildcard bench/*.c)))
HDRS    := $(wildcard lib/*.h)
MODEL_TABLES := $(sort $(wildcard share/models/default/*.tsv))
MODELS  := share/models/default.msk

.PHONY: all deps check report bench install clean test-run
.SECONDARY:
all: deps
	@$(MAKE) --no-print-directory build

deps:
	@sh mk/deps.sh

.PHONY: build
build: $(LIB_A) $(LIB_SO) $(BINS) $(UNIT) $(MODELS)

# LCM message types (share/lcm/*.lcm) -> C bindings by lcm-gen
$(BUILD)/gen/%.c $(BUILD)/gen/%.h: share/lcm/%.lcm
	@mkdir -p $(BUILD)/gen
	lcm-gen -c --c-cpath $(BUILD)/gen --c-hpath $(BUILD)/gen $<
$(BUILD)/gen/%.o: $(BUILD)/gen/%.c $(BUILD)/gen/%.h
	$(CC) $(CPPFLAGS) $(CFLAGS) -fPIC -w -c $< -o $@

$(BUILD)/lib/%.o: lib/%.c $(HDRS) $(LCM_H)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -fPIC -c $< -o $@
$(BUILD)/lib/%.o: lib/%.cc $(HDRS)
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -fPIC -c $< -o $@
$(LIB_A): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(LIB_SO): $(LIB_OBJ)
	$(CC) -shared -Wl,-soname,libmsk.so.$(SO_MAJOR) $(LDFLAGS) $^ $(LDLIBS) -o $@
	ln -sf libmsk.so.$(SO_VERSION) $(BUILD)/libmsk.so.$(SO_MAJOR)
	ln -sf libmsk.so.$(SO_VERSION) $(BUILD)/libmsk.so
$(BUILD)/bin/%: tools/%.c $(LIB_A) $(HDRS) $(LCM_H) $(wildcard tools/*.h)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@
$(BUILD)/tests/%: tests/unit/%.c tests/unit/tap.h $(LIB_A) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Itests/unit $(CFLAGS) $< $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@
$(BUILD)/bench/%: bench/%.c bench/bench.h $(LIB_A) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@

# The default model, compiled from its tables by mkmodel (not kept in git).
share/models/default.msk: $(MODEL_TABLES) $(BUILD)/bin/mkmodel
	$(BUILD)/bin/mkmodel -q -o $@ share/models/default

check: deps
	@$(MAKE) --no-print-directory build
	@$(MAKE) --no-print-directory fmu || echo "== no FMU (FMPy not installable?): tests/fmu skip =="
	@$(MAKE) --no-print-directory test-run
	@echo "== again under AddressSanitizer + UndefinedBehaviorSanitizer =="
	@$(MAKE) --no-print-directory BUILD=build-san SAN=1 build-san-only
	@$(MAKE) --no-print-directory BUILD=build-san SAN=1 test-run
	@echo "== fuzz harnesses: seed corpora replayed, then $(FUZZ_CHECK_TIME) s of fuzzing each =="
	@$(MAKE) --no-print-directory fuzz-check

# The FES sweep as a Slurm job array on a real single-node Slurm that the
# script starts on 127.0.0.1 and stops (mk/check-slurm.sh); not part of make
# check (it needs root and takes about 15 s); skips with a message where
# Slurm cannot start.
.PHONY: check-slurm
check-slurm:
	@MSK_DEPS_MORE="munge slurmctld slurmd slurm-client" sh mk/deps.sh
	@$(MAKE) --no-print-directory build
	@MSK_BIN=$(CURDIR)/$(BUILD)/bin sh mk/check-slurm.sh

.PHONY: build-san-only
build-san-only: $(LIB_A) $(BINS) $(UNIT)

test-run:
	@LC_ALL=C MSK_SHAREDIR=$(CURDIR)/share MSK_BIN=$(CURDIR)/$(BUILD)/bin XDG_CACHE_HOME=$(CURDIR)/$(BUILD)/cache \
	  MSK_UNIT=$(CURDIR)/$(BUILD)/tests MSK_SAN=$(SAN) sh tests/run.sh

report: deps
	@$(MAKE) --no-print-directory build
	@LC_ALL=C MSK_SHAREDIR=$(CURDIR)/share MSK_BIN=$(CURDIR)/$(BUILD)/bin sh mk/report.sh

bench: deps
	@$(MAKE) --no-print-directory build $(BENCHES)
	@LC_ALL=C MSK_SHAREDIR=$(CURDIR)/share MSK_BIN=$(CURDIR)/$(BUILD)/bin \
	  MSK_BENCH=$(CURDIR)/$(BUILD)/bench sh bench/run.sh

# make install: never runs the dependency step (mk/deps.sh); builds what is
# missing, then installs the tools, the static and the shared library
# (soname), libmsk.pc (pkg-config msk), the headers under include/msk/ (with
# the LCM types generated from share/lcm), the man pages and the data under
# share/msk, where the library finds it relative to its own location.
LIBDIR  ?= $(PREFIX)/lib
INCDIR  ?= $(PREFIX)/include/msk
SHAREDIR_I = $(PREFIX)/share/msk
install: build
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(SHAREDIR_I)/models \
	  $(DESTDIR)$(SHAREDIR_I)/data $(DESTDIR)$(SHAREDIR_I)/lcm $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(DESTDIR)$(PREFIX)/share/man/man5 $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCDIR)
	install -m 755 $(BINS) $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(MODELS) $(DESTDIR)$(SHAREDIR_I)/models
	cp -R share/models/default $(DESTDIR)$(SHAREDIR_I)/models/
	install -m 644 share/models/README $(DESTDIR)$(SHAREDIR_I)/models/
	cp -R share/data/. $(DESTDIR)$(SHAREDIR_I)/data/
	install -m 644 $(LCM_DEFS) $(DESTDIR)$(SHAREDIR_I)/lcm
	install -m 644 man/*.1 $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 644 man/*.5 $(DESTDIR)$(PREFIX)/share/man/man5
	install -d $(DESTDIR)$(PREFIX)/share/man/man7 && install -m 644 man/*.7 $(DESTDIR)$(PREFIX)/share/man/man7
	install -m 644 $(LIB_A) $(DESTDIR)$(LIBDIR)
	install -m 755 $(LIB_SO) $(DESTDIR)$(LIBDIR)
	ln -sf libmsk.so.$(SO_VERSION) $(DESTDIR)$(LIBDIR)/libmsk.so.$(SO_MAJOR)
	ln -sf libmsk.so.$(SO_VERSION) $(DESTDIR)$(LIBDIR)/libmsk.so
	install -m 644 lib/msk*.h $(LCM_H) $(DESTDIR)$(INCDIR)
	sed -e 's|@PREFIX@|$(PREFIX)|; s|@LIBDIR@|$(LIBDIR)|; s|@INCDIR@|$(INCDIR)|; s|@VERSION@|$(SO_VERSION)|' \
	  mk/libmsk.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/libmsk.pc
	ln -sf libmsk.pc $(DESTDIR)$(LIBDIR)/pkgconfig/msk.pc

# ---- fuzzing: tests/fuzz/fuzz_<name>.c (LLVMFuzzerTestOneInput over lib/),
# seed corpus generated by tests/fuzz/seed_<name>.sh OUTDIR.  The library is
# built again with clang under $(FUZZ_BUILD) (fuzzer-no-link + ASan + UBSan),
# each harness linked with -fsanitize=fuzzer.  tests/fuzz/run.sh drives it.
FUZZ_TIME       ?= 600
FUZZ_CHECK_TIME ?= 5
FUZZ_BUILD      ?= build-fuzz
FUZZ_CC         ?= clang
FUZZ_CXX        ?= clang++
FUZZ_BINS := $(patsubst tests/fuzz/%.c,$(BUILD)/fuzz/%,$(sort $(wildcard tests/fuzz/fuzz_*.c)))
# linked by the C++ driver: the library's Eigen module (linalg.cc) needs the
# C++ half of UBSan's runtime, which clang's C driver does not link
$(BUILD)/fuzz/%: tests/fuzz/%.c $(LIB_A) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@.o
	$(CXX) -fsanitize=fuzzer $@.o $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@

.PHONY: fuzz fuzz-check fuzz-bins
fuzz-bins: $(LIB_A) $(FUZZ_BINS)

fuzz: deps
	@$(MAKE) --no-print-directory build
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) FUZZ=1 CC=$(FUZZ_CC) CXX=$(FUZZ_CXX) fuzz-bins
	@MSK_BIN=$(CURDIR)/build/bin sh tests/fuzz/run.sh fuzz $(FUZZ_BUILD) $(FUZZ_TIME)

fuzz-check:
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) FUZZ=1 CC=$(FUZZ_CC) CXX=$(FUZZ_CXX) fuzz-bins
	@MSK_BIN=$(CURDIR)/build/bin sh tests/fuzz/run.sh check $(FUZZ_BUILD) $(FUZZ_CHECK_TIME)

clean:
	rm -rf build build-san $(FUZZ_BUILD) report share/models/*.msk

# ---- the model as an FMI 2.0 co-simulation FMU (fmu/, man/msk-fmu.7) ----
#   make fmu [MODEL=FILE.msk]  ->  build/fmu/msk.fmu
# The library is compiled again position-independent with hidden symbols
# (only fmi2* are exported) and linked in; ODE stays a shared library
# (Debian's libode.a is not position-independent): the .so needs libode8
# and the C/C++ runtime only.  The FMI headers are FMPy's (mk/fmpy.sh makes build/venv).
MODEL   ?= share/models/default.msk
FMU_DIR := $(BUILD)/fmu
FMU_LIB_C := $(filter-out lib/lcmio.c lib/view%.c,$(LIB_C))   # edge modules stay out of the FMU
FMU_OBJ := $(FMU_LIB_C:%.c=$(FMU_DIR)/obj/%.o) $(LIB_CC:%.cc=$(FMU_DIR)/obj/%.o)
FMU_PIC := -fPIC -fvisibility=hidden -ffunction-sections -fdata-sections
FMU_LIBS := $(shell pkg-config --libs ode 2>/dev/null) -lstdc++ -lm -lpthread
.PHONY: fmu
fmu: $(FMU_DIR)/msk.fmu $(FMU_DIR)/msk3.fmu
FMI_INC = "$$(sh mk/fmpy.sh include)"
$(FMU_DIR)/obj/lib/%.o: lib/%.c $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(FMU_PIC) -c $< -o $@
$(FMU_DIR)/obj/lib/%.o: lib/%.cc $(HDRS)
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(FMU_PIC) -c $< -o $@
$(FMU_DIR)/libmsk_pic.a: $(FMU_OBJ)
	rm -f $@ && ar rcs $@ $^
$(FMU_DIR)/obj/fmu/%.o: fmu/%.c fmu/fmu_vars.h $(HDRS) mk/fmpy.sh
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Ifmu -I$(FMI_INC) $(CFLAGS) $(FMU_PIC) -c $< -o $@
$(FMU_DIR)/mkmd: fmu/mkmd.c fmu/fmu_vars.c fmu/fmu_vars.h $(LIB_A)
	$(CC) $(CPPFLAGS) -Ifmu $(CFLAGS) fmu/mkmd.c fmu/fmu_vars.c $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@
$(FMU_DIR)/msk.so: $(FMU_DIR)/obj/fmu/fmu.o $(FMU_DIR)/obj/fmu/fmu3.o $(FMU_DIR)/obj/fmu/fmu_vars.o $(FMU_DIR)/libmsk_pic.a
	$(CC) -shared $(OPT) -o $@ $(FMU_DIR)/obj/fmu/fmu.o $(FMU_DIR)/obj/fmu/fmu3.o $(FMU_DIR)/obj/fmu/fmu_vars.o $(FMU_DIR)/libmsk_pic.a \
	  -Wl,--exclude-libs,ALL -Wl,--gc-sections -Wl,--no-undefined $(FMU_LIBS)
$(FMU_DIR)/msk.fmu: $(FMU_DIR)/msk.so $(FMU_DIR)/mkmd $(MODEL)
	rm -rf $(FMU_DIR)/pkg && mkdir -p $(FMU_DIR)/pkg/binaries/linux64 $(FMU_DIR)/pkg/resources
	cp $(FMU_DIR)/msk.so $(FMU_DIR)/pkg/binaries/linux64/msk.so
	cp $(MODEL) $(FMU_DIR)/pkg/resources/model.msk
	$(FMU_DIR)/mkmd $(FMU_DIR)/pkg/resources/model.msk $(FMU_DIR)/pkg/modelDescription.xml
	rm -f $@.tmp && cd $(FMU_DIR)/pkg && python3 -c 'import zipfile,os,sys; z=zipfile.ZipFile(sys.argv[1],"w",zipfile.ZIP_DEFLATED); [z.write(os.path.join(d,f),os.path.relpath(os.path.join(d,f),".")) for d,_,fs in sorted(os.walk(".")) for f in sorted(fs)]; z.close()' ../msk.fmu.tmp
	mv $@.tmp $@
# the FMI 3.0 variant (fmu/fmu3.c in the same msk.so; FMI 3.0's platform folder)
$(FMU_DIR)/msk3.fmu: $(FMU_DIR)/msk.so $(FMU_DIR)/mkmd $(MODEL)
	rm -rf $(FMU_DIR)/pkg3 && mkdir -p $(FMU_DIR)/pkg3/binaries/x86_64-linux $(FMU_DIR)/pkg3/resources
	cp $(FMU_DIR)/msk.so $(FMU_DIR)/pkg3/binaries/x86_64-linux/msk.so
	cp $(MODEL) $(FMU_DIR)/pkg3/resources/model.msk
	$(FMU_DIR)/mkmd -3 $(FMU_DIR)/pkg3/resources/model.msk $(FMU_DIR)/pkg3/modelDescription.xml
	rm -f $@.tmp && cd $(FMU_DIR)/pkg3 && python3 -c 'import zipfile,os,sys; z=zipfile.ZipFile(sys.argv[1],"w",zipfile.ZIP_DEFLATED); [z.write(os.path.join(d,f),os.path.relpath(os.path.join(d,f),".")) for d,_,fs in sorted(os.walk(".")) for f in sorted(fs)]; z.close()' ../msk3.fmu.tmp
	mv $@.tmp $@
# the FMU's overhead per step (make bench): a small C host dlopen-ing msk.so
$(BUILD)/bench/bench_fmu: bench/bench_fmu.c bench/bench.h fmu/fmu_vars.c fmu/fmu_vars.h $(LIB_A) $(HDRS) $(FMU_DIR)/msk.fmu
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Ifmu -I$(FMI_INC) $(CFLAGS) bench/bench_fmu.c fmu/fmu_vars.c $(LIB_A) $(LDFLAGS) $(LDLIBS) -ldl -o $@

# the viewer's page script (lib/view_page.js) as a C string for lib/view.c
$(BUILD)/gen/view_page.h: lib/view_page.js
	@mkdir -p $(@D)
	awk 'BEGIN { print "static const char view_page_js[] =" } { gsub(/\\/, "\\\\"); gsub(/"/, "\\\""); print "\"" $$0 "\\n\"" } END { print ";" }' $< > $@.tmp && mv $@.tmp $@
$(BUILD)/lib/view.o: $(BUILD)/gen/view_page.h

# the README's picture, drawn by mskview (headless Chromium)
doc/mskview-fig15.png: $(BUILD)/bin/mskview $(BUILD)/bin/fesgen $(BUILD)/bin/simulate
	MSK_SHAREDIR=$(CURDIR)/share $(BUILD)/bin/fesgen -g hip-flexion | MSK_SHAREDIR=$(CURDIR)/share $(BUILD)/bin/simulate > $(BUILD)/fig15.tsv
	MSK_SHAREDIR=$(CURDIR)/share $(BUILD)/bin/mskview -T msk -i -1 -W 640x560 -o $@ $(BUILD)/fig15.tsv
