# gonio -- appearance standards for reflection models and renderers.
#
#   make            library and tools (build/); never installs packages
#   make deps       install (as root) or name the Debian packages needed
#   make check      unit tests, tool tests, fuzz-input replay, the bad-input
#                   catalogue, man-page lint, the installed tree (a staged
#                   install: layout, headers, examples/ and every man-page
#                   example, RAYPATH unset), then the unit and tool tests
#                   and the replay again under ASan + UBSan
#   make fuzz       libFuzzer harnesses (clang), FUZZ_S seconds each
#   make demo       standard readings of example materials into out/
#   make bench      accuracy-versus-cost tables
#   make compat     vtrace's ray mode against rtrace and the .cal evaluator
#                   against rcalc on Radiance's library, when
#                   Radiance is on PATH (nothing otherwise)
#   make figures    data and plots into out/figures
#   make install    tools, library, headers, gonio.pc, man pages, cal/;
#                   PREFIX, DESTDIR honoured (make uninstall likewise)
#
# Sources are found by wildcard: a library module is a folder under src/,
# a tool is src/tools/NAME.c (helpers shared by tools: src/tools/tool_*.c),
# a unit test is tests/unit/test_NAME.c, a tool test tests/tools/NAME.sh (with tests/tools/lib.sh),
# a program using the installed library examples/NAME.c (make check).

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
FUZZ_SRC    := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_TARGETS := $(patsubst tests/fuzz/fuzz_%.c,%,$(FUZZ_SRC))
BENCHES     := $(patsubst tests/bench/%.c,%,$(BENCH_SRC))
MANS        := $(sort $(wildcard man/*.[1-9]))
MAN1        := $(filter %.1,$(MANS))
MAN3        := $(filter %.3,$(MANS))

# The library's version: SOVERSION changes with every incompatible change
# of the public headers or of what their functions do.
VERSION     = 0.1.0
SOVERSION   = 0
# What a program using the library includes (as <gonio/meter.h>, ...):
# installed flat under $(INCLUDEDIR)/gonio, their includes of each other
# made relative to that folder.  Every other header is internal.
PUBLIC_H    := src/base/err.h src/base/num.h src/cubature/cub.h \
	       src/models/brdf.h src/meter/meter.h src/fit/fit.h \
	       src/colour/lab.h src/colour/flop.h src/colour/coat.h \
	       src/colour/flop_plan.h \
	       src/cal/cal.h src/image/img.h src/radout/radw.h

LIB_OBJ         := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
TOOL_COMMON_OBJ := $(TOOL_COMMON:%.c=$(BUILD)/obj/%.o)
TEST_COMMON_OBJ := $(TEST_COMMON:%.c=$(BUILD)/obj/%.o)
PIC_OBJ         := $(LIB_SRC:%.c=$(BUILD)/pic/%.o)
LIB             := $(BUILD)/libgonio.a
SONAME          := libgonio.so.$(SOVERSION)
SHLIB           := $(BUILD)/libgonio.so.$(VERSION)
INC_DIR         := $(BUILD)/include/gonio
INC             := $(addprefix $(INC_DIR)/,$(notdir $(PUBLIC_H)) gonio.h)
PC              := $(BUILD)/gonio.pc
BINS            := $(TOOLS:%=$(BUILD)/bin/%)
TEST_BINS       := $(TESTS:%=$(BUILD)/tests/%)
BENCH_BINS      := $(BENCHES:%=$(BUILD)/bench/%)
FUZZ_COMMON_OBJ := $(BUILD)/obj/tests/fuzz/fuzzutil.o
REPLAY_BINS     := $(FUZZ_TARGETS:%=$(BUILD)/fuzz/replay-%)
FUZZ_BINS       := $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz-%)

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

ALL_CFLAGS  = $(WARN) -D_POSIX_C_SOURCE=200809L -Isrc -I$(BUILD)/gen -pthread \
	      $(DEP_CFLAGS) $(CFLAGS) $(EXTRA_CFLAGS)
ALL_LDFLAGS = -pthread $(LDFLAGS) $(EXTRA_LDFLAGS)

.PHONY: FORCE all deps deps-check check unit-tests tool-tests bad-inputs \
	fuzz fuzz-bins fuzz-replay man-lint man-examples install-check \
	regress sanitize valgrind demo bench figures install uninstall clean bless \
	compat
.SUFFIXES:
# Objects are intermediate files of the pattern rules; keep them.
.SECONDARY:

all: $(LIB) $(SHLIB) $(INC) $(PC) $(BINS)

deps:
	@scripts/deps build

deps-check:
	@scripts/deps build check

# `make V=1` shows the full commands.
Q = $(if $(V),,@)

# Files that record settings are written as $@.new and replace $@ only
# when they differ, so what depends on them is rebuilt only then.
# $(call update_file,'LINE' ...) is such a recipe.
replace_changed = if cmp -s $@.new $@; then rm -f $@.new; else mv -f $@.new $@; fi
update_file = @mkdir -p $(dir $@); printf '%s\n' $(1) >$@.new; $(replace_changed)
quote = '$(subst ','\'',$(1))'

# The compiler and its flags: changing them (`make CC=clang`, another
# CFLAGS) rebuilds the objects.
$(BUILD)/flags: FORCE
	$(call update_file,$(call quote,$(CC) $(ALL_CFLAGS) | $(CC) $(ALL_LDFLAGS)))

# The installed folders the tools search for .cal files (tool_path.c):
# `make install PREFIX=...` rebuilds the one object that holds them.
$(BUILD)/gen/tool_paths.h: FORCE
	$(call update_file,$(call quote,#define TOOL_BINDIR "$(patsubst %/,%,$(BINDIR))") \
		$(call quote,#define TOOL_CALDIR "$(SHAREDIR)/cal"))
$(BUILD)/obj/src/tools/tool_path.o: $(BUILD)/gen/tool_paths.h

FORCE:

$(BUILD)/obj/%.o: %.c $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CC      $<")
	$(Q)$(CC) $(ALL_CFLAGS) -MMD -MP -c $< -o $@

# The shared library's objects are position-independent; the static
# library and the tools keep the plain ones.
$(BUILD)/pic/%.o: %.c $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CC -fPIC $<")
	$(Q)$(CC) $(ALL_CFLAGS) -fPIC -MMD -MP -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	$(Q)rm -f $@
	$(Q)$(AR) rcs $@ $(LIB_OBJ)

# libgonio.so.VERSION with soname libgonio.so.SOVERSION, and the links a
# program finds it by at run time (soname) and at link time (-lgonio).
$(SHLIB): $(PIC_OBJ) $(BUILD)/flags
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--no-undefined \
		$(ALL_LDFLAGS) -o $@ $(PIC_OBJ) $(DEP_LIBS) -lm
	$(Q)ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	$(Q)ln -sf $(SONAME) $(BUILD)/libgonio.so

# A public header as installed: `#include "meter/meter.h"` becomes
# `#include "meter.h"`, found next to it in include/gonio.
define public_header
$(INC_DIR)/$(notdir $(1)): $(1)
	@mkdir -p $$(dir $$@)
	$$(Q)sed 's|^#include "[a-z]*/\([a-z_]*\.h\)"|#include "\1"|' $$< >$$@
endef
$(foreach h,$(PUBLIC_H),$(eval $(call public_header,$(h))))

$(INC_DIR)/gonio.h: Makefile
	@mkdir -p $(dir $@)
	$(Q){ echo '/* gonio.h -- every public header of the gonio library. */'; \
	  echo '#ifndef GONIO_H'; echo '#define GONIO_H'; echo; \
	  for h in $(notdir $(PUBLIC_H)); do echo "#include \"$$h\""; done; \
	  echo; echo '#endif'; } >$@

# gonio.pc for the PREFIX of this run (rewritten only when that changed).
$(PC): gonio.pc.in FORCE
	@mkdir -p $(dir $@)
	@sed -e 's|@PREFIX@|$(PREFIX)|g' \
		-e 's|@LIBDIR@|$(patsubst $(PREFIX)/%,$${prefix}/%,$(LIBDIR))|g' \
		-e 's|@INCLUDEDIR@|$(patsubst $(PREFIX)/%,$${prefix}/%,$(INCLUDEDIR))|g' \
		-e 's|@VERSION@|$(VERSION)|g' \
		-e 's|@PKGS@|$(PKGS)|g' gonio.pc.in >$@.new; $(replace_changed)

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

# A fuzz harness linked with a plain main() that replays files (any
# compiler), or with libFuzzer (clang's -fsanitize=fuzzer, make fuzz).
$(BUILD)/fuzz/replay-%: $(BUILD)/obj/tests/fuzz/fuzz_%.o \
		$(BUILD)/obj/tests/fuzz/replay.o $(FUZZ_COMMON_OBJ) $(LIB) $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(ALL_LDFLAGS) -o $@ $< $(BUILD)/obj/tests/fuzz/replay.o \
		$(FUZZ_COMMON_OBJ) $(LIB) $(DEP_LIBS) -lm

$(BUILD)/fuzz/fuzz-%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(FUZZ_COMMON_OBJ) \
		$(LIB) $(BUILD)/flags
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(ALL_LDFLAGS) -fsanitize=fuzzer -o $@ $< $(FUZZ_COMMON_OBJ) \
		$(LIB) $(DEP_LIBS) -lm

# ---- tests ---------------------------------------------------------------

check: deps-check
	$(MAKE) unit-tests tool-tests fuzz-replay bad-inputs man-lint \
		install-check regress
	$(MAKE) BUILD=$(BUILD)/san EXTRA_CFLAGS='$(SANITIZE)' \
		EXTRA_LDFLAGS='$(SANITIZE)' CFLAGS='-O1 -g' unit-tests tool-tests \
		fuzz-replay
	@echo "check: all test groups passed"

unit-tests: $(TEST_BINS) $(BINS)
	@scripts/run-tests unit $(TEST_BINS)

tool-tests: $(BINS)
	@scripts/run-tests tools $(BUILD)/bin $(filter-out %/lib.sh,$(wildcard tests/tools/*.sh))

# Every seed and crash file of tests/fuzz through its harness.
fuzz-replay: $(REPLAY_BINS)
	@scripts/fuzz replay $(BUILD)/fuzz $(FUZZ_TARGETS)

# libFuzzer with ASan + UBSan, FUZZ_S seconds per target, one after the
# other; new crash inputs land in tests/fuzz/TARGET/crashes/.
FUZZ_S     ?= 60
FUZZ_BUILD  = $(BUILD)/fuzz-clang
FUZZ_CFLAGS = -fsanitize=fuzzer-no-link,address,undefined \
	      -fno-sanitize-recover=all -fno-omit-frame-pointer
fuzz:
	@scripts/deps fuzz
	$(MAKE) BUILD=$(FUZZ_BUILD) CC=clang WERROR= CFLAGS='-O1 -g' \
		EXTRA_CFLAGS='$(FUZZ_CFLAGS)' \
		EXTRA_LDFLAGS='-fsanitize=address,undefined' fuzz-bins
	@scripts/fuzz run $(FUZZ_BUILD)/fuzz $(FUZZ_S) $(FUZZ_TARGETS)

fuzz-bins: $(FUZZ_BINS)

# The catalogue of hostile inputs in tests/bad (format: tests/bad/README.md).
bad-inputs: $(BINS)
	@tests/bad/run $(BUILD)/bin

man-lint:
	mandoc -T lint -W warning $(MANS)

# Section-3 examples link the build tree's static library.
man-examples: all
	@GONIO_CFLAGS='-I$(BUILD)/include' \
	GONIO_LIBS='$(LIB) $(DEP_LIBS) -lm -pthread' \
		scripts/man-examples $(BUILD)/bin $(MANS)

# Install into a staging root under build/, check what a user of the
# installed tree gets (scripts/install-check), then uninstall, which must
# leave no file behind.
STAGE = $(abspath $(BUILD))/stage
install-check: all
	@rm -rf $(STAGE)
	@$(MAKE) -s install DESTDIR=$(STAGE) >/dev/null
	@BINDIR='$(BINDIR)' LIBDIR='$(LIBDIR)' INCLUDEDIR='$(INCLUDEDIR)' \
	PKGCONFIGDIR='$(PKGCONFIGDIR)' MANDIR='$(MANDIR)' \
	SHAREDIR='$(SHAREDIR)' SONAME='$(SONAME)' SHLIB='$(notdir $(SHLIB))' \
	CC='$(CC)' scripts/install-check $(STAGE) $(BUILD)/bin
	@$(MAKE) -s uninstall DESTDIR=$(STAGE) >/dev/null
	@left=$$(find $(STAGE) ! -type d); [ -z "$$left" ] || \
		{ echo "install-check: left after uninstall: $$left"; exit 1; }
	@rm -rf $(STAGE)

# Regression pictures of the scenes, compared with tests/regress/ within
# the tolerance that script states; `make bless` replaces the references.
regress: $(BINS)
	@if [ -x scripts/regress ]; then scripts/regress $(BUILD) check; fi

# vtrace -rays against rtrace ray by ray, and the .cal evaluator against
# rcalc and rtrace on Radiance's own function library; says so and does
# nothing without Radiance on PATH (make check never needs it).
compat: $(BINS) $(BUILD)/tests/caleval
	@scripts/compat $(BUILD)
	@scripts/calcompat $(BUILD)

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

# install(1) replaces files rather than writing into them, so programs
# running the old library or tools keep their copy.  ldconfig refreshes
# the loader's cache only for a real install as root (not into DESTDIR).
install: all
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 \
		$(DESTDIR)$(MANDIR)/man3 $(DESTDIR)$(SHAREDIR)/cal \
		$(DESTDIR)$(LIBDIR) $(DESTDIR)$(PKGCONFIGDIR) \
		$(DESTDIR)$(INCLUDEDIR)/gonio
	install -m 755 $(BINS) $(DESTDIR)$(BINDIR)/
	install -m 644 $(MAN1) $(DESTDIR)$(MANDIR)/man1/
	install -m 644 $(MAN3) $(DESTDIR)$(MANDIR)/man3/
	install -m 644 cal/*.cal $(DESTDIR)$(SHAREDIR)/cal/
	install -m 644 $(LIB) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(SHLIB) $(DESTDIR)$(LIBDIR)/
	ln -sf $(notdir $(SHLIB)) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libgonio.so
	install -m 644 $(INC) $(DESTDIR)$(INCLUDEDIR)/gonio/
	install -m 644 $(PC) $(DESTDIR)$(PKGCONFIGDIR)/
	@if [ -z "$(DESTDIR)" ] && [ "$$(id -u)" -eq 0 ] && \
	    command -v ldconfig >/dev/null 2>&1; then \
		echo ldconfig; ldconfig; fi

uninstall:
	rm -f $(TOOLS:%=$(DESTDIR)$(BINDIR)/%)
	rm -f $(MAN1:man/%=$(DESTDIR)$(MANDIR)/man1/%)
	rm -f $(MAN3:man/%=$(DESTDIR)$(MANDIR)/man3/%)
	rm -f $(addprefix $(DESTDIR)$(LIBDIR)/,libgonio.a libgonio.so \
		$(SONAME) $(notdir $(SHLIB)))
	rm -f $(DESTDIR)$(PKGCONFIGDIR)/gonio.pc
	rm -rf $(DESTDIR)$(INCLUDEDIR)/gonio $(DESTDIR)$(SHAREDIR)

clean:
	rm -rf $(BUILD) $(OUT)

-include $(LIB_OBJ:.o=.d) $(PIC_OBJ:.o=.d) $(TOOL_COMMON_OBJ:.o=.d) $(TEST_COMMON_OBJ:.o=.d) \
	$(TOOL_SRC:%.c=$(BUILD)/obj/%.d) $(TEST_SRC:%.c=$(BUILD)/obj/%.d) \
	$(BENCH_SRC:%.c=$(BUILD)/obj/%.d) $(FUZZ_SRC:%.c=$(BUILD)/obj/%.d)
