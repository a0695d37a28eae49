# partusd: the real-time simulation daemon (server/*.c), linked with libpartus and
# libpartus-proto. server/bridge/ and server/cli/ build their own programs.
PARTUSD_SRC := $(sort $(wildcard server/*.c))
PARTUSD := $(BUILD)/partusd
LDLIBS_PARTUSD := -lwebsockets -lpthread

$(PARTUSD_SRC:%.c=$(BUILD)/%.o): CFLAGS += $(PROTO_CFLAGS)
$(PARTUSD_SRC:%.c=$(ASAN)/%.o): CFLAGS_BASE += $(PROTO_CFLAGS)

$(PARTUSD): $(PARTUSD_SRC:%.c=$(BUILD)/%.o) $(LIBPROTO) $(LIBPARTUS)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_PARTUSD) $(LDLIBS_ENGINE)

# The sanitizer build the integration tests can run (PARTUSD=build/asan/partusd).
$(ASAN)/partusd: $(PARTUSD_SRC:%.c=$(ASAN)/%.o) $(LIBPROTO_ASAN) $(LIBPARTUS_ASAN)
	$(CC) $(CFLAGS_BASE) -O1 $(SANFLAGS) $^ -o $@ $(LDLIBS_PARTUSD) $(LDLIBS_ENGINE)

.PHONY: partusd
partusd: $(PARTUSD)

BINARIES += $(PARTUSD)
TEST_PROGRAMS += $(ASAN)/partusd

# The C integration client (tests/integration/server_lws_client.c), run by server_lws_test.sh.
SERVER_CLIENT := $(BUILD)/tests/integration/server_lws_client
$(BUILD)/tests/integration/server_lws_client.o: CFLAGS += $(PROTO_CFLAGS)
$(SERVER_CLIENT): $(BUILD)/tests/integration/server_lws_client.o $(LIBPROTO)
	$(CC) $(CFLAGS) $^ -o $@ -lwebsockets $(LDLIBS_PROTO) -lm
TEST_PROGRAMS += $(SERVER_CLIENT)

# The streaming benchmark (tests/bench/stream_bench.c) talks to a real partusd over lws.
$(BUILD)/tests/bench/stream_bench.o: CFLAGS += $(PROTO_CFLAGS)
$(BUILD)/tests/bench/stream_bench: $(LIBPROTO) | $(PARTUSD)
$(BUILD)/tests/bench/stream_bench: LDLIBS_ENGINE := $(LIBPROTO) -lwebsockets $(LDLIBS_ENGINE)

# The engine run in-process that the tissue streaming test (server_tissue_test.py) compares
# partusd's frames with.
TISSUE_REFERENCE := $(BUILD)/tests/integration/tissue_reference
$(TISSUE_REFERENCE): $(BUILD)/tests/integration/tissue_reference.o $(LIBPARTUS)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_ENGINE)
TEST_PROGRAMS += $(TISSUE_REFERENCE)
