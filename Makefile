# Partus: one entry point.
#   make run    set up, build, start partusd on the default scenario and print its URL
#   make test   set up, build (normal and ASan+UBSan), run the whole suite
#   make bench  set up, build, write bench/results.json
#   make clean
# Parts of the tree add their own rules in a module.mk beside their sources.

CC       ?= gcc
BUILD    ?= build
ASAN     := $(BUILD)/asan
OPT      ?= -O2
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
WARN     := -Wall -Wextra -Werror
CFLAGS_BASE := -std=c11 -D_DEFAULT_SOURCE -D_GNU_SOURCE $(WARN) -fopenmp -g \
               -Iengine/include -Iengine/src -Itests/harness -I/usr/include/suitesparse
CFLAGS   := $(CFLAGS_BASE) $(OPT)
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
LDLIBS_ENGINE := -ljansson -lccd -lcholmod -lmeshoptimizer -lz -lm -fopenmp

.PHONY: all deps run test bench clean check-tests
.DEFAULT_GOAL := all

deps:
	@deploy/install-deps.sh

ENGINE_SRC := $(sort $(wildcard engine/src/*.c))
ENGINE_OBJ := $(ENGINE_SRC:%.c=$(BUILD)/%.o)
ENGINE_ASAN_OBJ := $(ENGINE_SRC:%.c=$(ASAN)/%.o)
LIBPARTUS := $(BUILD)/libpartus.a
LIBPARTUS_ASAN := $(ASAN)/libpartus.a

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

$(ASAN)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_BASE) -O1 $(SANFLAGS) -MMD -MP -c $< -o $@

$(LIBPARTUS): $(ENGINE_OBJ)
	@rm -f $@; ar rcs $@ $^

$(LIBPARTUS_ASAN): $(ENGINE_ASAN_OBJ)
	@rm -f $@; ar rcs $@ $^

# Headless runner.
PARTUS_CLI_SRC := $(sort $(wildcard engine/cli/*.c))
$(BUILD)/partus: $(PARTUS_CLI_SRC:%.c=$(BUILD)/%.o) $(LIBPARTUS)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_ENGINE)

# C test suites: every tests/{unit,validation}/*_test.c is one program linked with libpartus.
HARNESS_SRC := tests/harness/check.c
C_SUITES_SRC := $(sort $(wildcard tests/unit/*_test.c tests/validation/*_test.c))
C_SUITES := $(C_SUITES_SRC:%.c=$(BUILD)/%)
C_SUITES_ASAN := $(sort $(wildcard tests/unit/*_test.c))
C_SUITES_ASAN := $(C_SUITES_ASAN:%.c=$(ASAN)/%)

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(BUILD)/$(HARNESS_SRC:.c=.o) $(LIBPARTUS)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_ENGINE)

$(ASAN)/tests/%: $(ASAN)/tests/%.o $(ASAN)/$(HARNESS_SRC:.c=.o) $(LIBPARTUS_ASAN)
	$(CC) $(CFLAGS_BASE) -O1 $(SANFLAGS) $^ -o $@ $(LDLIBS_ENGINE)

# Benchmarks: every tests/bench/*_bench.c is one program printing "dotted.key value" lines.
BENCH_SRC := $(sort $(wildcard tests/bench/*_bench.c))
BENCH_PROGRAMS := $(BENCH_SRC:%.c=$(BUILD)/%)

BINARIES := $(if $(PARTUS_CLI_SRC),$(BUILD)/partus)
TEST_PROGRAMS := $(C_SUITES) $(C_SUITES_ASAN)
BENCH_TARGETS := $(BENCH_PROGRAMS)

-include $(sort $(wildcard */module.mk */*/module.mk))

all: $(BINARIES)

check-tests: all $(TEST_PROGRAMS)

test: deps
	@$(MAKE) --no-print-directory -j$(JOBS) check-tests
	@tests/run.sh $(BUILD)

bench: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all $(BENCH_TARGETS)
	@tests/bench/run.sh $(BUILD)

run: deps
	@$(MAKE) --no-print-directory -j$(JOBS) all
	@deploy/run-default.sh $(BUILD)

clean:
	rm -rf $(BUILD) bench web/dist

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# Keep intermediate objects so that rebuilding a test relinks only.
.SECONDARY:
