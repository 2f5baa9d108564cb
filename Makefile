# gonio -- appearance standards for reflection models and renderers.
#
#   make            library and tools (build/); never installs packages
#   make deps       install (as root) or name the Debian packages needed
#   make check      unit tests, tool tests, man-page lint and examples,
#                   then the unit and tool tests again under ASan + UBSan
#   make demo       standard readings of example materials into out/
#   make bench      accuracy-versus-cost tables
#   make figures    data and plots into out/figures
#   make install    PREFIX, DESTDIR honoured
#
# Sources are found by wildcard: a library module is a folder under src/,
# a tool is src/tools/NAME.c (helpers shared by tools: src/tools/tool_*.c),
# a unit test is tests/unit/test_NAME.c, a tool test tests/tools/NAME.sh.

include config.mk

BUILD ?= build
OUT   ?= out

LIB_SRC     := $(sort $(filter-out src/tools/%,$(wildcard src/*/*.c)))
TOOL_COMMON := $(sort $(wildcard src/tools/tool_*.c))
TOOL_SRC    := $(sort $(filter-out $(TOOL_COMMON),$(wildcard src/tools/*.c)))
TOOLS       := $(patsubst src/tools/%.c,%,$(TOOL_SRC))
TEST_SRC    := $(sort $(wildcard tests/unit/test_*.c))
TESTS       := $(patsubst tests/unit/%.c,%,$(TEST_SRC))
TEST_COMMON := $(sort $(wildcard tests/unit/testutil*.c))
BENCH_SRC   := $(sort $(wildcard tests/bench/bench_*.c))
BENCHES     := $(patsubst tests/bench/%.c,%,$(BENCH_SRC))
MANS        := $(sort $(wildcard man/*.[1-9]))

LIB_OBJ         := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
TOOL_COMMON_OBJ := $(TOOL_COMMON:%.c=$(BUILD)/obj/%.o)
TEST_COMMON_OBJ := $(TEST_COMMON:%.c=$(BUILD)/obj/%.o)
LIB             := $(BUILD)/libgonio.a
BINS            := $(TOOLS:%=$(BUILD)/bin/%)
TEST_BINS       := $(TESTS:%=$(BUILD)/tests/%)
BENCH_BINS      := $(BENCHES:%=$(BUILD)/bench/%)

# pkg-config runs once per query and make run, on first use (so `make deps`
# and `make clean` need none); a failed query stops the build with the way
# out instead of a missing png.h later.  Each variable below replaces
# itself with its value when first expanded.
PKGS       = libpng OpenEXR
pkg_run    = $(shell pkg-config $(1) 2>/dev/null && echo pkg-config-ok)
pkg_check  = $(if $(filter pkg-config-ok,$(1)),$(filter-out pkg-config-ok,$(1)),$(error \
	pkg-config $(2) failed; 'make deps' installs the packages (as root) or names them))
pkg_query  = $(call pkg_check,$(call pkg_run,$(1)),$(1))
DEP_CFLAGS = $(eval DEP_CFLAGS := $(call pkg_query,--cflags $(PKGS)))$(DEP_CFLAGS)
DEP_LIBS   = $(eval DEP_LIBS := $(call pkg_query,--libs $(PKGS)))$(DEP_LIBS)
TEST_LIBS  = $(eval TEST_LIBS := $(call pkg_query,--libs cmocka))$(TEST_LIBS)

ALL_CFLAGS  = $(WARN) -D_POSIX_C_SOURCE=200809L -Isrc -pthread \
	      $(DEP_CFLAGS) $(CFLAGS) $(EXTRA_CFLAGS)
ALL_LDFLAGS = -pthread $(LDFLAGS) $(EXTRA_LDFLAGS)

.PHONY: FORCE all deps deps-check check unit-tests tool-tests man-lint man-examples \
	regress sanitize valgrind demo bench figures install uninstall clean bless
.SUFFIXES:
# Objects are intermediate files of the pattern rules; keep them.
.SECONDARY:

all: $(BINS)

deps:
	@scripts/deps build

deps-check:
	@scripts/deps build check

# `make V=1` shows the full commands.
Q = $(if $(V),,@)

# The compiler and its flags, recorded so that changing them (`make
# CC=clang`, another CFLAGS) rebuilds the objects; the file is rewritten
# only when they differ.
BUILD_FLAGS = $(CC) $(ALL_CFLAGS) | $(CC) $(ALL_LDFLAGS)
$(BUILD)/flags: FORCE
	@mkdir -p $(dir $@)
	@printf '%s\n' '$(subst ','\'',$(BUILD_FLAGS))' >$@.new; \
	if cmp -s $@.new $@; then rm -f $@.new; else mv -f $@.new $@; fi

FORCE:

$(BUILD)/obj/%.o: %.c $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CC      $<")
	$(Q)$(CC) $(ALL_CFLAGS) -MMD -MP -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(Q)rm -f $@
	$(Q)$(AR) rcs $@ $(LIB_OBJ)

$(BUILD)/bin/%: $(BUILD)/obj/src/tools/%.o $(TOOL_COMMON_OBJ) $(LIB) $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(ALL_LDFLAGS) -o $@ $< $(TOOL_COMMON_OBJ) $(LIB) $(DEP_LIBS) -lm

$(BUILD)/tests/%: $(BUILD)/obj/tests/unit/%.o $(TEST_COMMON_OBJ) $(LIB) \
		$(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(ALL_LDFLAGS) -o $@ $< $(TEST_COMMON_OBJ) $(LIB) $(DEP_LIBS) $(TEST_LIBS) -lm

$(BUILD)/bench/%: $(BUILD)/obj/tests/bench/%.o $(LIB) $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(ALL_LDFLAGS) -o $@ $< $(LIB) $(DEP_LIBS) -lm

# ---- tests ---------------------------------------------------------------

check: deps-check
	$(MAKE) unit-tests tool-tests man-lint man-examples regress
	$(MAKE) BUILD=$(BUILD)/san EXTRA_CFLAGS='$(SANITIZE)' \
		EXTRA_LDFLAGS='$(SANITIZE)' CFLAGS='-O1 -g' unit-tests tool-tests
	@echo "check: all test groups passed"

unit-tests: $(TEST_BINS) $(BINS)
	@scripts/run-tests unit $(TEST_BINS)

tool-tests: $(BINS)
	@scripts/run-tests tools $(BUILD)/bin tests/tools/*.sh

man-lint:
	mandoc -T lint -W warning $(MANS)

man-examples: $(BINS)
	@scripts/man-examples $(BUILD)/bin $(MANS)

# Regression pictures of the scenes, compared with tests/regress/ within
# the tolerance that script states; `make bless` replaces the references.
regress: $(BINS)
	@if [ -x scripts/regress ]; then scripts/regress $(BUILD) check; fi

bless: $(BINS)
	@scripts/regress $(BUILD) bless

valgrind: $(TEST_BINS)
	@scripts/deps valgrind
	@scripts/run-tests valgrind $(TEST_BINS)

# ---- products ------------------------------------------------------------

demo: deps
	$(MAKE) all
	@scripts/demo $(BUILD)/bin $(OUT)

bench: $(BENCH_BINS) $(BINS)
	@scripts/bench $(BUILD) $(OUT)

figures: $(BINS)
	@scripts/deps figures
	@scripts/figures $(BUILD)/bin $(OUT)/figures

install: $(BINS)
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 \
		$(DESTDIR)$(SHAREDIR)/cal
	cp -f $(BINS) $(DESTDIR)$(BINDIR)/
	cp -f $(MANS) $(DESTDIR)$(MANDIR)/man1/
	if [ -n "$$(ls cal)" ]; then cp -f cal/* $(DESTDIR)$(SHAREDIR)/cal/; fi

uninstall:
	rm -f $(TOOLS:%=$(DESTDIR)$(BINDIR)/%)
	rm -f $(MANS:man/%=$(DESTDIR)$(MANDIR)/man1/%)
	rm -rf $(DESTDIR)$(SHAREDIR)

clean:
	rm -rf $(BUILD) $(OUT)

-include $(LIB_OBJ:.o=.d) $(TOOL_COMMON_OBJ:.o=.d) $(TEST_COMMON_OBJ:.o=.d) \
	$(TOOL_SRC:%.c=$(BUILD)/obj/%.d) $(TEST_SRC:%.c=$(BUILD)/obj/%.d) \
	$(BENCH_SRC:%.c=$(BUILD)/obj/%.d)
