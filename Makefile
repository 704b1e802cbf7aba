# Makefile - transreg: one non-recursive Makefile.
#   make            build build/transreg and build/libtransreg.a
#   make check      install missing packages, build, run all tests
#   make asan       the same under AddressSanitizer + UBSan
#   make demo       build, create a registry, submit the example, show it
#   make bench      parse and submit throughput, as ratios to strtod
#   make fuzz       run every fuzz target (clang), FUZZ_SECONDS each
#   make check-pg   the test suite against PostgreSQL: $TRANSREG_TEST_PG,
#                   else a private cluster on loopback (tests/pg/with-pg.sh)

PREFIX ?= /usr/local
BUILD ?= build
WERROR ?= -Werror
CFLAGS ?= -O2 -g
CC ?= cc
CXX ?= c++
CXXFLAGS ?= -O2 -g
FUZZ_SECONDS ?= 30

WARN = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes \
       -Wmissing-prototypes -Wformat=2 -Wvla -Wwrite-strings \
       -Wpointer-arith -Wcast-qual -Wundef $(WERROR)

PKGS = sqlite3 jansson libsodium libarchive libxml-2.0 hidapi-hidraw
DEPS_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
DEPS_LIBS := $(shell pkg-config --libs $(PKGS) 2>/dev/null || \
    echo -lsqlite3 -ljansson -lsodium -larchive -lxml2 -lhidapi-hidraw) -lm

# The PostgreSQL engine (libpq) is built in unless WITH_PG=0; such a
# build refuses postgresql:// URIs.
WITH_PG ?= 1
ifeq ($(WITH_PG),1)
DEPS_CFLAGS += $(shell pkg-config --cflags libpq 2>/dev/null || \
    echo -I/usr/include/postgresql) -DTR_WITH_PG=1
DEPS_LIBS += $(shell pkg-config --libs libpq 2>/dev/null || echo -lpq)
endif

# SAN stays out of CFLAGS, so that `make CFLAGS=...` cannot drop it.
ifdef SANITIZE
SAN = -fsanitize=$(SANITIZE) -fno-sanitize-recover=all -fno-omit-frame-pointer
endif

ALL_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -I. \
    -I$(BUILD)/gen $(WARN) $(DEPS_CFLAGS) $(SAN) $(CPPFLAGS) $(CFLAGS) -MMD -MP

LIB_SRC = $(sort $(wildcard common/*.c db/*.c ingest/*.c export/*.c qa/*.c))
# C++ only where a C++ library is the real component (CGAL), each file
# behind a C interface.
LIB_CXX = $(sort $(wildcard export/*.cc))
LIB_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(LIB_SRC)) \
    $(patsubst %.cc,$(BUILD)/%.o,$(LIB_CXX)) $(BUILD)/gen/schema_sql.o \
    $(BUILD)/gen/schema_pg_sql.o
ALL_CXXFLAGS = -std=c++17 -I. -Wall -Wextra $(WERROR) $(SAN) $(CPPFLAGS) \
    $(CXXFLAGS) -MMD -MP
# The program links with the C++ driver when the library holds C++.
LINK = $(if $(LIB_CXX),$(CXX),$(CC))
CXX_LIBS = $(if $(LIB_CXX),-lgmp -lmpfr)
CLI_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(sort $(wildcard cli/*.c)))
UNIT_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(sort $(wildcard tests/unit/*.c)))
TOOL_BIN = $(BUILD)/mkexample
BENCH_BIN = $(BUILD)/bench-parse $(BUILD)/bench-audit $(BUILD)/bench-klems
SCHEMA = $(sort $(wildcard schema/*.sql))
SCHEMA_PG = $(sort $(wildcard schema/pg/*.sql))

all: $(BUILD)/transreg

$(BUILD)/libtransreg.a: $(LIB_OBJ)
	$(AR) rcs $@ $^

$(BUILD)/transreg: $(CLI_OBJ) $(BUILD)/libtransreg.a
	$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/unit-tests: $(UNIT_OBJ) $(BUILD)/libtransreg.a
	$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/mkexample: $(BUILD)/examples/tools/mkexample.o
	$(CC) $(SAN) $(LDFLAGS) -o $@ $^ -lm

$(BUILD)/bench-parse: $(BUILD)/bench/bench_parse.o $(BUILD)/libtransreg.a
	$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-audit: $(BUILD)/bench/bench_audit.o $(BUILD)/libtransreg.a
	$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-klems: $(BUILD)/bench/bench_klems.o $(BUILD)/libtransreg.a
	$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/gen/schema_sql.c: $(SCHEMA) tools/sql2c.sh
	@mkdir -p $(@D)
	sh tools/sql2c.sh $@ $(SCHEMA)

$(BUILD)/gen/schema_sql.o: $(BUILD)/gen/schema_sql.c
	$(CC) $(ALL_CFLAGS) -Wno-overlength-strings -c -o $@ $<

$(BUILD)/gen/schema_pg_sql.c: $(SCHEMA_PG) tools/sql2c.sh
	@mkdir -p $(@D)
	sh tools/sql2c.sh -n tr_migrations_pg $@ $(SCHEMA_PG)

$(BUILD)/gen/schema_pg_sql.o: $(BUILD)/gen/schema_pg_sql.c
	$(CC) $(ALL_CFLAGS) -Wno-overlength-strings -c -o $@ $<

# The objects that differ with WITH_PG are rebuilt when it changes.
$(BUILD)/db/db.o $(BUILD)/db/db_pg.o: $(BUILD)/gen/with_pg.$(WITH_PG)
$(BUILD)/gen/with_pg.$(WITH_PG):
	@mkdir -p $(@D)
	@rm -f $(BUILD)/gen/with_pg.*
	@touch $@

$(BUILD)/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(BUILD)/%.o: %.cc
	@mkdir -p $(@D)
	$(CXX) $(ALL_CXXFLAGS) -c -o $@ $<

deps:
	@sh tools/deps.sh

check: deps
	@$(MAKE) --no-print-directory $(BUILD)/transreg $(BUILD)/unit-tests \
	    $(TOOL_BIN)
	sh tests/run.sh $(BUILD)

# Unit and CLI tests, and the concurrency check, on PostgreSQL.
check-pg: deps
	@sh tools/deps.sh pg
	@$(MAKE) --no-print-directory WITH_PG=1 $(BUILD)/transreg \
	    $(BUILD)/unit-tests $(TOOL_BIN)
	sh tests/pg/with-pg.sh sh tests/pg/check.sh $(BUILD)

asan: deps
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/asan \
	    SANITIZE=address,undefined CFLAGS='-O1 -g' check

demo: deps
	@$(MAKE) --no-print-directory $(BUILD)/transreg
	sh examples/demo.sh $(BUILD)/transreg

bench: deps
	@$(MAKE) --no-print-directory $(BUILD)/transreg $(BENCH_BIN) $(TOOL_BIN)
	sh bench/run.sh $(BUILD)

fuzz:
	@sh tools/deps.sh fuzz
	sh tests/fuzz/run.sh $(BUILD) $(FUZZ_SECONDS)

examples: $(TOOL_BIN)
	sh examples/regen.sh $(BUILD)

install: $(BUILD)/transreg
	install -D -m 755 $(BUILD)/transreg $(DESTDIR)$(PREFIX)/bin/transreg

clean:
	rm -rf $(BUILD)

.PHONY: all deps check check-pg asan demo bench fuzz examples install clean

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(UNIT_OBJ:.o=.d)
