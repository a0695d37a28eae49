# partus-bridge (haptic devices) and the server end of the haptic link.
# libpartus-bridge.a holds everything but the programs' mains: partusd links it for the
# server end (link_server.h, coupling.h), the unit tests for the pure pieces.
BRIDGE_DIR := server/bridge
BRIDGE_MAINS := $(BRIDGE_DIR)/bridge_main.c $(BRIDGE_DIR)/peer_main.c
BRIDGE_LIB_SRC := $(filter-out $(BRIDGE_MAINS),$(sort $(wildcard $(BRIDGE_DIR)/*.c)))
BRIDGE_LIB := $(BUILD)/libpartus-bridge.a
BRIDGE_LIB_ASAN := $(ASAN)/libpartus-bridge.a
BRIDGE_LDLIBS := -ldl -lpthread

$(BRIDGE_LIB): $(BRIDGE_LIB_SRC:%.c=$(BUILD)/%.o)
	@rm -f $@; ar rcs $@ $^

$(BRIDGE_LIB_ASAN): $(BRIDGE_LIB_SRC:%.c=$(ASAN)/%.o)
	@rm -f $@; ar rcs $@ $^

$(BUILD)/partus-bridge: $(BUILD)/$(BRIDGE_DIR)/bridge_main.o $(BRIDGE_LIB) $(LIBPARTUS)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_ENGINE) $(BRIDGE_LDLIBS)

$(BUILD)/partus-bridge-peer: $(BUILD)/$(BRIDGE_DIR)/peer_main.o $(BRIDGE_LIB) $(LIBPARTUS)
	$(CC) $(CFLAGS) $^ -o $@ $(LDLIBS_ENGINE) $(BRIDGE_LDLIBS)

# Sanitizer builds of both programs, for the integration tests under ASan+UBSan.
$(ASAN)/partus-bridge: $(ASAN)/$(BRIDGE_DIR)/bridge_main.o $(BRIDGE_LIB_ASAN) $(LIBPARTUS_ASAN)
	$(CC) $(CFLAGS_BASE) -O1 $(SANFLAGS) $^ -o $@ $(LDLIBS_ENGINE) $(BRIDGE_LDLIBS)

$(ASAN)/partus-bridge-peer: $(ASAN)/$(BRIDGE_DIR)/peer_main.o $(BRIDGE_LIB_ASAN) $(LIBPARTUS_ASAN)
	$(CC) $(CFLAGS_BASE) -O1 $(SANFLAGS) $^ -o $@ $(LDLIBS_ENGINE) $(BRIDGE_LDLIBS)

BINARIES += $(BUILD)/partus-bridge $(BUILD)/partus-bridge-peer $(BRIDGE_LIB)
TEST_PROGRAMS += $(ASAN)/partus-bridge $(ASAN)/partus-bridge-peer

# Unit suites of the bridge's pure pieces link the library and see its headers.
BRIDGE_UNIT := $(sort $(wildcard tests/unit/bridge_*_test.c))
$(BRIDGE_UNIT:%.c=$(BUILD)/%): $(BRIDGE_LIB)
$(BRIDGE_UNIT:%.c=$(ASAN)/%): $(BRIDGE_LIB_ASAN)
$(BRIDGE_UNIT:%.c=$(BUILD)/%.o): CFLAGS += -I$(BRIDGE_DIR)
$(BRIDGE_UNIT:%.c=$(ASAN)/%.o): CFLAGS_BASE += -I$(BRIDGE_DIR)
$(BRIDGE_UNIT:%.c=$(BUILD)/%) $(BRIDGE_UNIT:%.c=$(ASAN)/%): LDLIBS_ENGINE += $(BRIDGE_LDLIBS)
