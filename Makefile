# envmap: `make` builds ./envmap, `make test` runs every test, `make demo`
# shows the mission. Missing Debian packages are installed first (deps).

CC ?= cc
CXX ?= c++
ifeq ($(origin CC),default)
CC := gcc
endif
ifeq ($(origin CXX),default)
CXX := g++
endif
PREFIX ?= /usr/local
DESTDIR ?=
OPT ?= -O3 -g
WERROR ?= -Werror
SANITIZE ?=

WARN := -Wall -Wextra -Wshadow -Wdouble-promotion
CWARN := $(WARN) -Wstrict-prototypes -Wmissing-prototypes
CPPFLAGS += -Iinclude -MMD -MP
# no errno or FP traps from libm: nothing here reads them, and without them
# the sampler's batch loops vectorise
CFLAGS += -std=c11 -D_POSIX_C_SOURCE=200809L $(OPT) $(CWARN) $(WERROR) -fopenmp \
	-fno-math-errno -fno-trapping-math
CXXFLAGS += -std=c++17 $(OPT) $(WARN) $(WERROR) -fopenmp

# set by make fuzz: instrument everything for libFuzzer's coverage
FUZZ_CFLAGS ?=
CFLAGS += $(FUZZ_CFLAGS)
CXXFLAGS += $(FUZZ_CFLAGS)

# Build output as git's and the kernel's: one short line per step
# ("CC src/core/layout.c"); `make V=1` prints the full commands.
V ?= 0
ifeq ($(V),1)
Q :=
say = @true
else
Q := @
say = @printf '  %-6s %s\n'
endif

BUILD := build
ifneq ($(SANITIZE),)
BUILD := build/san
SANFLAGS := -fsanitize=$(SANITIZE) -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS += $(SANFLAGS)
CXXFLAGS += $(SANFLAGS)
LDFLAGS += $(SANFLAGS)
endif

# Lazily expanded: evaluated after `deps` has installed pkg-config and the
# libraries. Embree 3 ships no .pc file.
EXR_CFLAGS = $(shell pkg-config --cflags OpenEXR)
LIBS = $(shell pkg-config --libs OpenEXR libpng stb) -lembree3 -fopenmp -lm

CORE_SRC := $(wildcard src/core/*.c)
ADAPTER_C := $(wildcard src/io/*.c src/scene/*.c src/render/*.c)
ADAPTER_CXX := $(wildcard src/io/*.cpp)
CLI_SRC := $(filter-out src/cli/main.c,$(wildcard src/cli/*.c))
TEST_SRC := $(wildcard tests/test_*.c)

obj = $(patsubst %.c,$(BUILD)/%.o,$(patsubst %.cpp,$(BUILD)/%.o,$(1)))
LIB_OBJ := $(call obj,$(CORE_SRC) $(ADAPTER_C) $(ADAPTER_CXX))
CLI_OBJ := $(call obj,$(CLI_SRC))
MAIN_OBJ := $(call obj,src/cli/main.c)
TEST_BIN := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))
TEST_REF_OBJ := $(call obj,$(wildcard tests/ref_*.cpp))

.PHONY: all deps test unit cli-test fuzz-replay fuzz fuzz-run valgrind demo bench install uninstall clean lint-man

# the plain build is ./envmap; a sanitized one (SANITIZE=...) lives in
# build/san/envmap, so the two never mix objects
ifeq ($(SANITIZE),)
ENVMAP := envmap
else
ENVMAP := $(BUILD)/envmap
endif

all: $(ENVMAP)

deps:
	@sh tools/deps.sh

$(ENVMAP): $(LIB_OBJ) $(CLI_OBJ) $(MAIN_OBJ) | deps
	$(say) LD $@
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ $(LIBS)

$(BUILD)/%.o: %.c | deps
	@mkdir -p $(dir $@)
	$(say) CC $<
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) -c -o $@ $<

$(BUILD)/%.o: %.cpp | deps
	@mkdir -p $(dir $@)
	$(say) CXX $<
	$(Q)$(CXX) $(CPPFLAGS) $(EXR_CFLAGS) $(CXXFLAGS) -c -o $@ $<

# Tests link the engine and adapters, plus the CLI's pure helpers.
TEST_CLI_OBJ := $(call obj,src/cli/cli_args.c src/cli/cli_diag.c src/cli/cli_opt.c src/cli/cli_json.c)

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(LIB_OBJ) $(TEST_CLI_OBJ) $(TEST_REF_OBJ) | deps
	$(say) LD $@
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ $(LIBS) -lcmocka

test: unit cli-test fuzz-replay lint-man
	@echo "make test: all passed"

unit: $(TEST_BIN)
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; $$t; done

# every end-to-end script in tests/cli (lib.sh is their shared helpers)
CLI_TESTS := $(filter-out tests/cli/lib.sh,$(wildcard tests/cli/*.sh))

cli-test: $(ENVMAP)
	@set -e; for t in $(CLI_TESTS); do sh $$t ./$(ENVMAP); done

lint-man: | deps
	@mandoc -Tlint -Wwarning man/envmap.1 && echo "man/envmap.1: mandoc -Tlint clean"

# Fuzz targets (tests/fuzz/fuzz_NAME.c, libFuzzer's entry point). make
# test replays each over its seed corpus and the saved crashers with a
# plain driver; make fuzz runs them under libFuzzer (clang) for
# FUZZ_SECONDS each, adding what it finds to build/libfuzzer/corpus and
# crashes to tests/crashers/NAME/.
FUZZ_TARGETS := obj mtl png hdr ldr exr layout vectors options ktx2 ktx dds bakemeta
FUZZ_SECONDS ?= 60
FUZZ_REPLAY := $(patsubst %,$(BUILD)/fuzz/replay_%,$(FUZZ_TARGETS))

$(BUILD)/fuzz/replay_%: $(BUILD)/tests/fuzz/fuzz_%.o $(BUILD)/tests/fuzz/replay.o $(LIB_OBJ) $(TEST_CLI_OBJ) | deps
	@mkdir -p $(dir $@)
	$(say) LD $@
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ $(LIBS)

fuzz-replay: $(FUZZ_REPLAY)
	@set -e; for t in $(FUZZ_TARGETS); do \
		$(BUILD)/fuzz/replay_$$t tests/fuzz/corpus/$$t tests/crashers/$$t; done

fuzz: | deps
	@sh tools/deps.sh clang libclang-rt-14-dev
	$(MAKE) CC=clang CXX=clang++ BUILD=build/libfuzzer SANITIZE=address,undefined WERROR= \
		FUZZ_CFLAGS=-fsanitize=fuzzer-no-link fuzz-run

fuzz-run: $(LIB_OBJ) $(TEST_CLI_OBJ) $(patsubst %,$(BUILD)/tests/fuzz/fuzz_%.o,$(FUZZ_TARGETS))
	@set -e; for t in $(FUZZ_TARGETS); do \
		$(CXX) -fsanitize=fuzzer,address,undefined -o $(BUILD)/fuzz_$$t \
			$(BUILD)/tests/fuzz/fuzz_$$t.o $(LIB_OBJ) $(TEST_CLI_OBJ) $(LIBS); \
		mkdir -p $(BUILD)/corpus/$$t tests/crashers/$$t; \
		echo "== fuzz $$t for $(FUZZ_SECONDS) s"; \
		$(BUILD)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 \
			-artifact_prefix=tests/crashers/$$t/ $(BUILD)/corpus/$$t tests/fuzz/corpus/$$t \
			2>&1 | grep -E '^#[0-9]+.*DONE|^Done|ERROR|SUMMARY' || true; \
	done

# The plain ./envmap (valgrind and the sanitizers do not mix) under
# valgrind's memcheck on a set of lookup, convert, info, diff, bake and
# error-path runs (tests/valgrind.sh): any invalid access, uninitialised
# use or definite/indirect leak fails. About two minutes.
valgrind: | deps
	@sh tools/deps.sh valgrind
	@$(MAKE) --no-print-directory SANITIZE= envmap
	@sh tests/valgrind.sh ./envmap

demo: envmap
	@sh tools/demo.sh ./envmap build/demo

BENCH_BIN := $(BUILD)/bench/bench_resample
BENCH_OBJ := $(BUILD)/bench/bench_obj
BENCH_EMBREE := $(BUILD)/bench/bench_embree
BENCH_QUALITY := $(BUILD)/bench/bench_quality

$(BUILD)/bench/%: $(BUILD)/bench/%.o $(LIB_OBJ) | deps
	$(say) LD $@
	$(Q)$(CXX) $(LDFLAGS) -o $@ $^ $(LIBS)

bench: envmap $(BENCH_BIN) $(BENCH_OBJ) $(BENCH_EMBREE) $(BENCH_QUALITY)
	@sh bench/lookup.sh ./envmap
	@sh bench/convert.sh ./envmap $(BENCH_BIN)
	@$(BENCH_OBJ)
	@sh bench/bake.sh ./envmap $(BENCH_EMBREE)
	@sh bench/ibl.sh ./envmap $(BUILD)/bench/bench_ibl
	@sh bench/bake_cycles.sh ./envmap $(BENCH_QUALITY) $(BENCH_EMBREE)

# bash completion where bash-completion loads it on demand; zsh's in its
# site-functions, pointed at the bash one (tools/completion/_envmap)
BASHCOMPDIR ?= $(PREFIX)/share/bash-completion/completions
ZSHCOMPDIR ?= $(PREFIX)/share/zsh/site-functions

install: envmap
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 \
		$(DESTDIR)$(BASHCOMPDIR) $(DESTDIR)$(ZSHCOMPDIR)
	install -m 755 envmap $(DESTDIR)$(PREFIX)/bin/envmap
	install -m 644 man/envmap.1 $(DESTDIR)$(PREFIX)/share/man/man1/envmap.1
	install -m 644 tools/completion/envmap.bash $(DESTDIR)$(BASHCOMPDIR)/envmap
	sed 's|@BASH_COMPLETION@|$(BASHCOMPDIR)/envmap|' tools/completion/_envmap >$(DESTDIR)$(ZSHCOMPDIR)/_envmap
	chmod 644 $(DESTDIR)$(ZSHCOMPDIR)/_envmap

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/envmap $(DESTDIR)$(PREFIX)/share/man/man1/envmap.1 \
		$(DESTDIR)$(BASHCOMPDIR)/envmap $(DESTDIR)$(ZSHCOMPDIR)/_envmap

clean:
	rm -rf build envmap

-include $(shell find build -name '*.d' 2>/dev/null)
