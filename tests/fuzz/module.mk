# libFuzzer targets: every tests/fuzz/*_fuzz.c, built with clang against the engine's and
# protocol's sources (instrumented), and run for a bounded time by tests/integration/fuzz_test.sh.
FUZZ_CC ?= clang
FUZZ_FLAGS := -std=c11 -D_DEFAULT_SOURCE -D_GNU_SOURCE -g -O1 -fopenmp -Wno-pass-failed -fsanitize=fuzzer-no-link,address,undefined \
              -Iengine/include -Iengine/src -Iprotocol/include -I/usr/include/suitesparse
FUZZ_LIB_SRC := $(sort $(wildcard engine/src/*.c protocol/src/*.c))
FUZZ_LIB_OBJ := $(FUZZ_LIB_SRC:%.c=$(BUILD)/fuzz/%.o)
FUZZ_SRC := $(sort $(wildcard tests/fuzz/*_fuzz.c))
FUZZ_PROGRAMS := $(FUZZ_SRC:tests/fuzz/%.c=$(BUILD)/fuzz/%)

$(BUILD)/fuzz/%.o: %.c
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_FLAGS) -MMD -MP -c $< -o $@

$(BUILD)/fuzz/%_fuzz: $(BUILD)/fuzz/tests/fuzz/%_fuzz.o $(FUZZ_LIB_OBJ)
	$(FUZZ_CC) $(FUZZ_FLAGS) -fsanitize=fuzzer $^ -o $@ $(LDLIBS_ENGINE)

TEST_PROGRAMS += $(FUZZ_PROGRAMS)
