# msk -- muscle-driven simulation of the human lower limb.
#   make            build lib + tools (installs missing Debian packages first)
#   make check      build, then run every test, then again under ASan+UBSan
#   make report     build, then run the main job on the default model
#   make bench      benchmarks (bench/)
#   make install PREFIX=/usr/local DESTDIR=
#   make clean
PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
SAN     ?= 0
CC      ?= cc
CXX     ?= c++

PKGS    := ode ccd nlopt lcm libxml-2.0 eigen3
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs ode ccd nlopt lcm libxml-2.0 2>/dev/null)

OPT     ?= -O2
ifeq ($(SAN),1)
OPT     := -O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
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

LIB_C   := $(sort $(wildcard lib/*.c))
LIB_CC  := $(sort $(wildcard lib/*.cc))
LCM_DEFS := $(sort $(wildcard share/lcm/*.lcm))
LCM_H   := $(LCM_DEFS:share/lcm/%.lcm=$(BUILD)/gen/%.h)
LCM_OBJ := $(LCM_DEFS:share/lcm/%.lcm=$(BUILD)/gen/%.o)
LIB_OBJ := $(LIB_C:%.c=$(BUILD)/%.o) $(LIB_CC:%.cc=$(BUILD)/%.o) $(LCM_OBJ)
LIB_A   := $(BUILD)/libmsk.a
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
build: $(LIB_A) $(BINS) $(UNIT) $(MODELS)

# LCM message types (share/lcm/*.lcm) -> C bindings by lcm-gen
$(BUILD)/gen/%.c $(BUILD)/gen/%.h: share/lcm/%.lcm
	@mkdir -p $(BUILD)/gen
	lcm-gen -c --c-cpath $(BUILD)/gen --c-hpath $(BUILD)/gen $<
$(BUILD)/gen/%.o: $(BUILD)/gen/%.c $(BUILD)/gen/%.h
	$(CC) $(CPPFLAGS) $(CFLAGS) -w -c $< -o $@

$(BUILD)/lib/%.o: lib/%.c $(HDRS) $(LCM_H)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(BUILD)/lib/%.o: lib/%.cc $(HDRS)
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@
$(LIB_A): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/bin/%: tools/%.c $(LIB_A) $(HDRS) $(LCM_H) $(wildcard tools/*.h)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@
$(BUILD)/tests/%: tests/unit/%.c tests/unit/tap.h $(LIB_A) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Itests/unit $(CFLAGS) $< $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@
$(BUILD)/bench/%: bench/%.c $(LIB_A) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB_A) $(LDFLAGS) $(LDLIBS) -o $@

# The default model, compiled from its tables by mkmodel (not kept in git).
share/models/default.msk: $(MODEL_TABLES) $(BUILD)/bin/mkmodel
	$(BUILD)/bin/mkmodel -q -o $@ share/models/default

check: deps
	@$(MAKE) --no-print-directory build
	@$(MAKE) --no-print-directory test-run
	@echo "== again under AddressSanitizer + UndefinedBehaviorSanitizer =="
	@$(MAKE) --no-print-directory BUILD=build-san SAN=1 build-san-only
	@$(MAKE) --no-print-directory BUILD=build-san SAN=1 test-run

.PHONY: build-san-only
build-san-only: $(LIB_A) $(BINS) $(UNIT)

test-run:
	@LC_ALL=C MSK_SHAREDIR=$(CURDIR)/share MSK_BIN=$(CURDIR)/$(BUILD)/bin \
	  MSK_UNIT=$(CURDIR)/$(BUILD)/tests MSK_SAN=$(SAN) sh tests/run.sh

report: deps
	@$(MAKE) --no-print-directory build
	@LC_ALL=C MSK_SHAREDIR=$(CURDIR)/share MSK_BIN=$(CURDIR)/$(BUILD)/bin sh mk/report.sh

bench: deps
	@$(MAKE) --no-print-directory build $(BENCHES)
	@LC_ALL=C MSK_SHAREDIR=$(CURDIR)/share MSK_BIN=$(CURDIR)/$(BUILD)/bin \
	  MSK_BENCH=$(CURDIR)/$(BUILD)/bench sh bench/run.sh

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/msk/models \
	  $(DESTDIR)$(PREFIX)/share/msk/data $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(DESTDIR)$(PREFIX)/share/man/man5 $(DESTDIR)$(PREFIX)/lib $(DESTDIR)$(PREFIX)/include
	install -m 755 $(BINS) $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(MODELS) $(DESTDIR)$(PREFIX)/share/msk/models
	cp -R share/models/default $(DESTDIR)$(PREFIX)/share/msk/models/
	-cp -R share/data/. $(DESTDIR)$(PREFIX)/share/msk/data/
	-cp -R share/lcm $(DESTDIR)$(PREFIX)/share/msk/ 2>/dev/null
	install -m 644 man/*.1 $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 644 man/*.5 $(DESTDIR)$(PREFIX)/share/man/man5
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib
	install -m 644 lib/msk*.h $(DESTDIR)$(PREFIX)/include

clean:
	rm -rf build build-san report share/models/*.msk

# the viewer's page script (lib/view_page.js) as a C string for lib/view.c
$(BUILD)/gen/view_page.h: lib/view_page.js
	@mkdir -p $(@D)
	awk 'BEGIN { print "static const char view_page_js[] =" } { gsub(/\\/, "\\\\"); gsub(/"/, "\\\""); print "\"" $$0 "\\n\"" } END { print ";" }' $< > $@.tmp && mv $@.tmp $@
$(BUILD)/lib/view.o: $(BUILD)/gen/view_page.h

# the README's picture, drawn by mskview (headless Chromium)
doc/mskview-fig15.png: $(BUILD)/bin/mskview $(BUILD)/bin/fesgen $(BUILD)/bin/simulate
	MSK_SHAREDIR=$(CURDIR)/share $(BUILD)/bin/fesgen -g hip-flexion | MSK_SHAREDIR=$(CURDIR)/share $(BUILD)/bin/simulate > $(BUILD)/fig15.tsv
	MSK_SHAREDIR=$(CURDIR)/share $(BUILD)/bin/mskview -T msk -i -1 -W 640x560 -o $@ $(BUILD)/fig15.tsv
