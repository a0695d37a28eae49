# libpartus-proto: the partus.v1 wire protocol (protocol/src/*.c), shared by partusd, the bridge
# and partusctl; the golden-vector generator; and the flags the proto_* unit tests need.
PROTO_SRC := $(sort $(wildcard protocol/src/*.c))
LIBPROTO := $(BUILD)/libpartus-proto.a
LIBPROTO_ASAN := $(ASAN)/libpartus-proto.a
PROTO_CFLAGS := -Iprotocol/include
LDLIBS_PROTO := -ljansson -lz

$(BUILD)/protocol/%.o: CFLAGS += $(PROTO_CFLAGS)
$(ASAN)/protocol/%.o: CFLAGS_BASE += $(PROTO_CFLAGS)

$(LIBPROTO): $(PROTO_SRC:%.c=$(BUILD)/%.o)
	@rm -f $@; ar rcs $@ $^

$(LIBPROTO_ASAN): $(PROTO_SRC:%.c=$(ASAN)/%.o)
	@rm -f $@; ar rcs $@ $^

# protocol/vectors/*.frames and *.json are written by this program (make proto-vectors).
$(BUILD)/protocol/make_vectors: $(BUILD)/protocol/tools/make_vectors.o $(LIBPROTO)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_PROTO) -lm

.PHONY: proto-vectors
proto-vectors: $(BUILD)/protocol/make_vectors
	$(BUILD)/protocol/make_vectors protocol/vectors

PROTO_TESTS := $(patsubst %.c,%,$(sort $(wildcard tests/unit/proto_*_test.c)))
$(PROTO_TESTS:%=$(BUILD)/%.o): CFLAGS += $(PROTO_CFLAGS)
$(PROTO_TESTS:%=$(ASAN)/%.o): CFLAGS_BASE += $(PROTO_CFLAGS)
$(PROTO_TESTS:%=$(BUILD)/%): $(LIBPROTO)
$(PROTO_TESTS:%=$(BUILD)/%): LDLIBS_ENGINE := $(LIBPROTO) $(LDLIBS_ENGINE)
$(PROTO_TESTS:%=$(ASAN)/%): $(LIBPROTO_ASAN)
$(PROTO_TESTS:%=$(ASAN)/%): LDLIBS_ENGINE := $(LIBPROTO_ASAN) $(LDLIBS_ENGINE)

BINARIES += $(LIBPROTO)
TEST_PROGRAMS += $(LIBPROTO_ASAN)
