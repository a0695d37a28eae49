# partusctl: command-line client of partusd over partus.v1 (server/cli/*.c), linked with
# libpartus-proto and libwebsockets; an ASan+UBSan copy for the integration tests.
PARTUSCTL_SRC := $(sort $(wildcard server/cli/*.c))
PARTUSCTL := $(BUILD)/partusctl
LDLIBS_PARTUSCTL := -lwebsockets -ljansson -lz -lm

$(PARTUSCTL_SRC:%.c=$(BUILD)/%.o): CFLAGS += $(PROTO_CFLAGS)
$(PARTUSCTL_SRC:%.c=$(ASAN)/%.o): CFLAGS_BASE += $(PROTO_CFLAGS)

$(PARTUSCTL): $(PARTUSCTL_SRC:%.c=$(BUILD)/%.o) $(LIBPROTO)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_PARTUSCTL)

$(ASAN)/partusctl: $(PARTUSCTL_SRC:%.c=$(ASAN)/%.o) $(LIBPROTO_ASAN)
	$(CC) $(CFLAGS_BASE) -O1 $(SANFLAGS) $^ -o $@ $(LDLIBS_PARTUSCTL)

BINARIES += $(PARTUSCTL)
TEST_PROGRAMS += $(ASAN)/partusctl
