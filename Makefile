# Makefile - transreg: one non-recursive Makefile.
#   make            build build/transreg and build/libtransreg.a
#   make check      build, run all tests (installs nothing: tools/deps.sh
#                   first); make check -j2 runs two scripts at a time,
#                   make check T=t_serve only the scripts named so
#   V=1             print every command in full (quiet by default)
#   make asan       the same under AddressSanitizer + UBSan
#   make demo       build, create a registry, submit the example, show it
#   make bench      parse and submit throughput, as ratios to strtod;
#                   HTTP req/s and latency, as ratios to a static server;
#                   one vs two server processes on one registry
#   make bench-scale  10 000 products / 50 000 versions: search and page
#                   latency, audit per version, database size per product
#   make fuzz       run every fuzz target (clang), FUZZ_SECONDS each
#   make reliability  concurrency (both engines), SIGKILL crash consistency,
#                   disk full / read-only, valgrind, a short fuzz run
#   make check-pg   the test suite against PostgreSQL: $TRANSREG_TEST_PG,
#                   else a private cluster on loopback (tests/pg/with-pg.sh)
#   make install    PREFIX=/usr/local DESTDIR=: program, library, headers,
#                   transreg.pc, man pages, schema, bash completion
#   make uninstall  remove what make install installed

PREFIX ?= /usr/local
BUILD ?= build
WERROR ?= -Werror
CFLAGS ?= -O2 -g
CC ?= cc
CXX ?= c++
CXXFLAGS ?= -O2 -g
FUZZ_SECONDS ?= 30

# Quiet by default: "  CC  file"; make V=1 prints every command.
V ?= 0
ifeq ($(V),0)
Q = @
say = @printf '  %-6s %s\n' $(1) $(2);
else
Q =
say =
endif

WARN = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes \
       -Wmissing-prototypes -Wformat=2 -Wvla -Wwrite-strings \
       -Wpointer-arith -Wcast-qual -Wundef $(WERROR)

PKGS = sqlite3 jansson libsodium nettle libarchive libxml-2.0 \
    hidapi-hidraw
DEPS_CFLAGS := $(shell pkg-config --cflags $(PKGS) libmicrohttpd 2>/dev/null)
DEPS_LIBS := $(shell pkg-config --libs $(PKGS) 2>/dev/null || \
    echo -lsqlite3 -ljansson -lsodium -lnettle -larchive -lxml2 \
    -lhidapi-hidraw) -lpthread -lm -ldl

# Plugins: shared objects that keep a heavy library out of every command
# that does not use it, loaded with dlopen on first use (common/plugin.h:
# next to the program, ../lib/transreg/ beside it, or where 'make
# install' puts them, $(LIBDIR)/transreg/).  Each exports only its
# tr_*_plugin_* entry points (tools/plugin.map).
#   $(IMAGE_SO)  OpenImageIO (common/image.cc), when an image is read or
#                written
#   $(PG_SO)     the PostgreSQL engine (db/db_pg.c, libpq), when a
#                postgresql:// registry is opened
#   $(CURL_SO)   libcurl (cli/curl_plugin.c), by 'mirror pull'
#   $(SERVE_SO)  the server (server/, libmicrohttpd), by 'serve'; it calls
#                the library in the program, which exports what it uses
# -z defs: a symbol the plugin lacks is a link error, not a failed
# dlopen (not with a sanitizer, whose runtime only the program links).
PLUGIN_LDFLAGS = -shared -Wl,--version-script=tools/plugin.map \
    $(if $(SANITIZE),,-Wl,-z,defs)
CURL_SO = $(BUILD)/transreg-curl.so
CURL_CFLAGS := $(shell pkg-config --cflags libcurl 2>/dev/null)
CURL_LIBS := $(shell pkg-config --libs libcurl 2>/dev/null || echo -lcurl)

# The PostgreSQL engine (libpq) is built, as the plugin $(PG_SO), unless
# WITH_PG=0; such a build refuses postgresql:// URIs.
WITH_PG ?= 1
PG_SO = $(BUILD)/transreg-pg.so
PG_SRC = db/db_pg.c
ifeq ($(WITH_PG),1)
DEPS_CFLAGS += -DTR_WITH_PG=1
PG_CFLAGS := $(shell pkg-config --cflags libpq 2>/dev/null || \
    echo -I/usr/include/postgresql)
PG_LIBS := $(shell pkg-config --libs libpq 2>/dev/null || echo -lpq)
PG_PLUGIN = $(PG_SO)
endif

# SAN stays out of CFLAGS, so that `make CFLAGS=...` cannot drop it.
ifdef SANITIZE
SAN = -fsanitize=$(SANITIZE) -fno-sanitize-recover=all -fno-omit-frame-pointer
endif

# tools/banned.h, force-included: atof, atoi, sprintf, strcpy, strcat,
# strtok and sscanf are compile errors in every C file.
ALL_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -I. \
    -I$(BUILD)/gen -include tools/banned.h $(WARN) $(DEPS_CFLAGS) $(SAN) \
    $(CPPFLAGS) $(CFLAGS) -MMD -MP

LIB_SRC = $(filter-out $(PG_SRC),$(sort $(wildcard common/*.c num/*.c db/*.c \
    ingest/*.c export/*.c qa/*.c app/*.c)))
# C++ only where a C++ library is the real component (CGAL, OpenImageIO),
# each file behind a C interface.  OpenImageIO (common/image.cc) is not in
# the library but in a plugin loaded on first use (common/image.c says
# why): $(IMAGE_SO), installed under $(LIBDIR)/transreg/.
LIB_CXX = $(sort $(wildcard ingest/*.cc export/*.cc))
IMAGE_SO = $(BUILD)/transreg-image.so
OIIO_CFLAGS := $(shell pkg-config --cflags OpenImageIO 2>/dev/null)
OIIO_LIBS := $(shell pkg-config --libs OpenImageIO 2>/dev/null || \
    echo -lOpenImageIO -lOpenImageIO_Util)
LIB_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(LIB_SRC)) \
    $(patsubst %.cc,$(BUILD)/%.o,$(LIB_CXX)) $(BUILD)/gen/schema_sql.o \
    $(BUILD)/gen/schema_pg_sql.o
ALL_CXXFLAGS = -std=c++17 -I. -Wall -Wextra $(WERROR) $(SAN) $(CPPFLAGS) \
    $(CXXFLAGS) -MMD -MP
# The program links with the C++ driver when the library holds C++.
LINK = $(if $(LIB_CXX),$(CXX),$(CC))
CXX_LIBS = $(if $(LIB_CXX),-lgmp -lmpfr)
CURL_SRC = cli/curl_plugin.c
CLI_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(filter-out $(CURL_SRC),\
    $(sort $(wildcard cli/*.c))))
SERVE_SO = $(BUILD)/transreg-serve.so
SERVE_SYMS = $(BUILD)/gen/serve-syms.ld $(BUILD)/gen/serve-syms.dyn
MHD_LIBS := $(shell pkg-config --libs libmicrohttpd jansson 2>/dev/null || \
    echo -lmicrohttpd -ljansson)
PLUGINS = $(IMAGE_SO) $(CURL_SO) $(SERVE_SO) $(PG_PLUGIN)
# The server (server/): above the library's layers, the plugin
# $(SERVE_SO).
SERVER_OBJ = $(patsubst %.c,$(BUILD)/pic/%.o,$(sort $(wildcard server/*.c)))
UNIT_OBJ = $(patsubst %.c,$(BUILD)/%.o,$(sort $(wildcard tests/unit/*.c)))
TOOL_BIN = $(BUILD)/mkexample
BENCH_BIN = $(BUILD)/bench-parse $(BUILD)/bench-audit $(BUILD)/bench-klems \
    $(BUILD)/bench-lumimg $(BUILD)/bench-load $(BUILD)/bench-run
SCHEMA = $(sort $(wildcard schema/*.sql))
SCHEMA_PG = $(sort $(wildcard schema/pg/*.sql))
MAN_PAGES = $(sort $(wildcard man/*.1))

all: $(BUILD)/transreg $(PLUGINS)

$(BUILD)/libtransreg.a: $(LIB_OBJ)
	$(call say,AR,$@)rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/transreg: $(CLI_OBJ) $(BUILD)/libtransreg.a $(SERVE_SYMS)
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $(CLI_OBJ) \
	    $(BUILD)/gen/serve-syms.ld $(BUILD)/libtransreg.a \
	    -Wl,--dynamic-list=$(BUILD)/gen/serve-syms.dyn $(DEPS_LIBS) $(CXX_LIBS)

# What the server plugin calls in the library: linked into the program
# (serve-syms.ld, EXTERN) and exported from it (serve-syms.dyn), and
# nothing else of the program is.
$(BUILD)/gen/serve-syms.dyn: $(SERVER_OBJ) $(BUILD)/libtransreg.a
	@mkdir -p $(@D)
	$(call say,GEN,$@)nm -u --format=posix $(SERVER_OBJ) | \
	    awk '{ print $$1 }' | sort -u >$@.undef && \
	    nm -g --defined-only --format=posix $(BUILD)/libtransreg.a | \
	    awk 'NF >= 2 && $$2 ~ /^[TDRBV]$$/ { print $$1 }' | \
	    sort -u >$@.lib && comm -12 $@.undef $@.lib >$@.list && \
	    { echo '{'; sed 's/.*/	&;/' $@.list; echo '};'; } >$@.tmp && \
	    { printf 'EXTERN('; tr '\n' ' ' <$@.list; echo ')'; } \
	    >$(BUILD)/gen/serve-syms.ld && rm -f $@.undef $@.lib && \
	    mv $@.tmp $@
$(BUILD)/gen/serve-syms.ld: $(BUILD)/gen/serve-syms.dyn

$(SERVE_SO): $(SERVER_OBJ) tools/serve-plugin.map
	$(call say,LINK,$@)$(CC) $(SAN) $(LDFLAGS) -shared \
	    -Wl,--version-script=tools/serve-plugin.map -o $@ $(SERVER_OBJ) \
	    $(MHD_LIBS) -lpthread -ldl

$(BUILD)/pic/server/plugin.o $(BUILD)/cli/cmd_serve.o: $(BUILD)/gen/build_id.h

$(BUILD)/cli/cmd_serve.o: ALL_CFLAGS += \
    -DTR_SERVER_PLUGIN='"$(LIBDIR)/transreg/transreg-serve.so"'

# The image plugin: common/image.cc and OpenImageIO, nothing of the
# library.  TR_IMAGE_PLUGIN is where 'make install' puts it.
$(IMAGE_SO): common/image.cc
	@mkdir -p $(@D)
	$(call say,CXX,$@)$(CXX) $(ALL_CXXFLAGS) $(OIIO_CFLAGS) -fPIC -shared $(LDFLAGS) -o $@ \
	    common/image.cc $(OIIO_LIBS)

$(BUILD)/common/image.o: ALL_CFLAGS += \
    -DTR_IMAGE_PLUGIN='"$(LIBDIR)/transreg/transreg-image.so"'

# The PostgreSQL plugin: db/db_pg.c with its own copy of common/err.c,
# compiled position-independent, and libpq.
$(PG_SO): $(BUILD)/pic/db/db_pg.o $(BUILD)/pic/common/err.o tools/plugin.map
	$(call say,LINK,$@)$(CC) $(SAN) $(LDFLAGS) $(PLUGIN_LDFLAGS) -o $@ \
	    $(filter %.o,$^) $(PG_LIBS) -lm

$(BUILD)/pic/db/db_pg.o: ALL_CFLAGS += $(PG_CFLAGS)

$(BUILD)/db/db.o: ALL_CFLAGS += \
    -DTR_DB_PG_PLUGIN='"$(LIBDIR)/transreg/transreg-pg.so"'

# The libcurl plugin of 'mirror pull'.
$(CURL_SO): $(BUILD)/pic/cli/curl_plugin.o tools/plugin.map
	$(call say,LINK,$@)$(CC) $(SAN) $(LDFLAGS) $(PLUGIN_LDFLAGS) -o $@ \
	    $(filter %.o,$^) $(CURL_LIBS)

$(BUILD)/pic/cli/curl_plugin.o: ALL_CFLAGS += $(CURL_CFLAGS)

$(BUILD)/cli/cmd_mirror.o: ALL_CFLAGS += \
    -DTR_CURL_PLUGIN='"$(LIBDIR)/transreg/transreg-curl.so"'

$(BUILD)/unit-tests: $(UNIT_OBJ) $(BUILD)/libtransreg.a
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/mkexample: $(BUILD)/examples/tools/mkexample.o
	$(call say,LINK,$@)$(CC) $(SAN) $(LDFLAGS) -o $@ $^ -lm

$(BUILD)/bench-parse: $(BUILD)/bench/bench_parse.o $(BUILD)/libtransreg.a
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-audit: $(BUILD)/bench/bench_audit.o $(BUILD)/libtransreg.a
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-klems: $(BUILD)/bench/bench_klems.o $(BUILD)/libtransreg.a
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-lumimg: $(BUILD)/bench/bench_lumimg.o $(BUILD)/libtransreg.a
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-load: $(BUILD)/bench/bench_load.o $(BUILD)/libtransreg.a
	$(call say,LINK,$@)$(LINK) $(SAN) $(LDFLAGS) -o $@ $^ $(DEPS_LIBS) $(CXX_LIBS)

$(BUILD)/bench-run: $(BUILD)/bench/bench_run.o
	$(call say,LINK,$@)$(CC) $(SAN) $(LDFLAGS) -o $@ $^

$(BUILD)/gen/schema_sql.c: $(SCHEMA) tools/sql2c.sh
	@mkdir -p $(@D)
	$(call say,GEN,$@)sh tools/sql2c.sh $@ $(SCHEMA)

$(BUILD)/gen/schema_sql.o: $(BUILD)/gen/schema_sql.c
	$(call say,CC,$@)$(CC) $(ALL_CFLAGS) -Wno-overlength-strings -c -o $@ $<

$(BUILD)/gen/schema_pg_sql.c: $(SCHEMA_PG) tools/sql2c.sh
	@mkdir -p $(@D)
	$(call say,GEN,$@)sh tools/sql2c.sh -n tr_db__migrations_pg $@ $(SCHEMA_PG)

$(BUILD)/gen/schema_pg_sql.o: $(BUILD)/gen/schema_pg_sql.c
	$(call say,CC,$@)$(CC) $(ALL_CFLAGS) -Wno-overlength-strings -c -o $@ $<

# The build's identity, part of every export cache key (app/export.c):
# the SHA-256 of every source the library's output depends on and of the
# compilers and flags, so that a registry never serves bytes that another
# build made (TR_VERSION alone changes only at a release).
BUILD_ID_SRC = $(sort $(LIB_SRC) $(PG_SRC) $(LIB_CXX) common/image.cc $(wildcard \
    common/*.h num/*.h db/*.h ingest/*.h export/*.h qa/*.h app/*.h) \
    $(SCHEMA) $(SCHEMA_PG)) Makefile
$(BUILD)/gen/build_id.h: $(BUILD_ID_SRC)
	@mkdir -p $(@D)
	$(call say,GEN,$@){ cat $(BUILD_ID_SRC); echo '$(CC) $(CXX) $(CFLAGS) $(CXXFLAGS) $(CPPFLAGS) $(SAN)'; } | \
	    sha256sum | awk '{ printf "#define TR_BUILD_ID \"%s\"\n", $$1 }' >$@.tmp && mv $@.tmp $@

$(BUILD)/app/export.o: $(BUILD)/gen/build_id.h

# The man pages, compiled in for 'transreg help'.
$(BUILD)/gen/man_pages.h: $(MAN_PAGES) tools/man2c.sh
	@mkdir -p $(@D)
	$(call say,GEN,$@)sh tools/man2c.sh $@ $(MAN_PAGES)

$(BUILD)/cli/cmd_help.o: $(BUILD)/gen/man_pages.h

# The objects that differ with WITH_PG are rebuilt when it changes.
$(BUILD)/db/db.o: $(BUILD)/gen/with_pg.$(WITH_PG)
$(BUILD)/gen/with_pg.$(WITH_PG):
	@mkdir -p $(@D)
	@rm -f $(BUILD)/gen/with_pg.*
	@touch $@

$(BUILD)/%.o: %.c
	@mkdir -p $(@D)
	$(call say,CC,$<)$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(BUILD)/pic/%.o: %.c
	@mkdir -p $(@D)
	$(call say,CC,$<)$(CC) $(ALL_CFLAGS) -fPIC -c -o $@ $<

$(BUILD)/%.o: %.cc
	@mkdir -p $(@D)
	$(call say,CXX,$<)$(CXX) $(ALL_CXXFLAGS) -c -o $@ $<

deps:
	@sh tools/deps.sh

# make check installs nothing (tools/deps.sh first, as README says); it
# runs the scripts as many at a time as make's -j (make check -j2), and
# with T=NAME only the scripts whose name holds NAME.
JOBS ?= $(or $(patsubst -j%,%,$(filter -j%,$(MAKEFLAGS))),1)
T ?=
check:
	@$(MAKE) --no-print-directory $(BUILD)/transreg $(BUILD)/unit-tests \
	    $(TOOL_BIN) $(PLUGINS)
	sh tests/run.sh -j $(JOBS) $(BUILD) $(T)

# Unit and CLI tests, and the concurrency check, on PostgreSQL.
check-pg: deps
	@sh tools/deps.sh pg
	@$(MAKE) --no-print-directory WITH_PG=1 $(BUILD)/transreg \
	    $(BUILD)/unit-tests $(TOOL_BIN) $(PLUGINS) $(PG_SO)
	sh tests/pg/with-pg.sh sh tests/pg/check.sh $(BUILD)

# Leaks are checked by valgrind in make reliability (definite and
# indirect are errors there), not by LeakSanitizer here: its tracer
# crashed at exit ("Tracer caught signal 11 ... LeakSanitizer has
# encountered a fatal error") in one process in about a thousand that
# had loaded the OpenImageIO plugin (a bundle export), failing a test
# that had done everything right, twice in CI.  Every other
# AddressSanitizer and UBSan check stays on.
asan:
	@ASAN_OPTIONS=detect_leaks=0 $(MAKE) --no-print-directory \
	    BUILD=$(BUILD)/asan SANITIZE=address,undefined CFLAGS='-O1 -g' check

# The demo wants the image plugin too (the report's PNG and EXR maps);
# without OpenImageIO it goes on without it, and says so.
demo: deps
	@$(MAKE) --no-print-directory $(BUILD)/transreg
	@$(MAKE) --no-print-directory $(CURL_SO) $(SERVE_SO) $(PG_PLUGIN)
	@$(MAKE) --no-print-directory $(IMAGE_SO) || echo "make demo: skipped \
	the image plugin $(IMAGE_SO): it did not build (it needs OpenImageIO: \
	sh tools/deps.sh); the report and the bundle will have no PNG or EXR \
	maps, and say so" >&2
	sh examples/demo.sh $(BUILD)/transreg

bench: deps
	@sh tools/deps.sh bench
	@$(MAKE) --no-print-directory $(BUILD)/transreg $(BENCH_BIN) $(TOOL_BIN) \
	    $(PLUGINS)
	sh bench/run.sh $(BUILD)

bench-scale: deps
	@sh tools/deps.sh bench
	@$(MAKE) --no-print-directory $(BUILD)/transreg $(PLUGINS)
	sh bench/scale.sh $(BUILD)

fuzz:
	@sh tools/deps.sh fuzz
	sh tests/fuzz/run.sh $(BUILD) $(FUZZ_SECONDS)

# tests/reliability/run.sh; the valgrind build differs only by
# -DCGAL_DISABLE_ROUNDING_MATH_CHECK (valgrind does not emulate the FPU
# rounding modes CGAL checks for at start-up), and has no image plugin
# (OpenImageIO loads libhwy, whose start-up runs rdtscp, which valgrind
# cannot emulate): its reports are written without their PNG/EXR maps.
RELIABILITY_FUZZ_SECONDS ?= 5
reliability: deps
	@sh tools/deps.sh pg fuzz reliability
	@$(MAKE) --no-print-directory $(BUILD)/transreg $(PLUGINS)
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/valgrind \
	    CPPFLAGS='$(CPPFLAGS) -DCGAL_DISABLE_ROUNDING_MATH_CHECK' \
	    $(BUILD)/valgrind/transreg $(BUILD)/valgrind/transreg-curl.so \
	    $(BUILD)/valgrind/transreg-serve.so \
	    $(if $(PG_PLUGIN),$(BUILD)/valgrind/transreg-pg.so)
	sh tests/reliability/run.sh $(BUILD) $(BUILD)/valgrind \
	    $(RELIABILITY_FUZZ_SECONDS)

examples: $(TOOL_BIN)
	sh examples/regen.sh $(BUILD)

# make install PREFIX=/usr DESTDIR=/tmp/stage: the program, the static
# library with its public headers (under include/transreg/, keeping their
# directories) and transreg.pc, the man pages, the schema migrations and
# the bash completion.  make uninstall removes exactly those files.
BINDIR ?= $(PREFIX)/bin
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
DATADIR ?= $(PREFIX)/share
MANDIR ?= $(DATADIR)/man
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
BASHCOMPDIR ?= $(DATADIR)/bash-completion/completions
VERSION = $(shell sed -n 's/^\#define TR_VERSION[^"]*"\(.*\)"/\1/p' \
    common/version.h)
# The library's directories, in layer order (docs/development.md).  Its
# public headers are every header there but the internal ones, which are
# named *_int.h (their functions tr_MODULE__name); the public ones are
# installed under include/transreg/, keeping their directories.
HDR_DIRS = common num ingest qa export db app
PUBLIC_HDR = $(sort $(filter-out %_int.h,$(foreach d,$(HDR_DIRS),\
    $(wildcard $(d)/*.h))))
# What a program linking the static library needs besides it: the shared
# libraries of the dependencies, as the program links them (not their
# own Libs.private, which 'pkg-config --static' would add for a
# Requires.private), and the C++ runtime when the library holds C++.
PC_CFLAGS = $(filter-out -DTR_WITH_PG=1,$(DEPS_CFLAGS))
PC_LIBS = $(DEPS_LIBS) $(if $(LIB_CXX),$(CXX_LIBS) -lstdc++)
# pkg-config paths relative to ${prefix}, so that --define-variable works.
pcdir = $(patsubst $(PREFIX)%,$${prefix}%,$(1))

install: $(BUILD)/transreg $(BUILD)/libtransreg.a $(PLUGINS)
	install -d "$(DESTDIR)$(BINDIR)" "$(DESTDIR)$(LIBDIR)" \
	    "$(DESTDIR)$(LIBDIR)/transreg" \
	    "$(DESTDIR)$(PKGCONFIGDIR)" "$(DESTDIR)$(MANDIR)/man1" \
	    "$(DESTDIR)$(DATADIR)/transreg/schema/pg" "$(DESTDIR)$(BASHCOMPDIR)"
	install -m 755 $(BUILD)/transreg "$(DESTDIR)$(BINDIR)/transreg"
	install -m 644 $(BUILD)/libtransreg.a "$(DESTDIR)$(LIBDIR)/libtransreg.a"
	for p in $(notdir $(PLUGINS)); do \
	    install -m 755 $(BUILD)/$$p "$(DESTDIR)$(LIBDIR)/transreg/$$p" || \
	    exit 1; done
	for h in $(PUBLIC_HDR); do \
	    install -D -m 644 $$h "$(DESTDIR)$(INCLUDEDIR)/transreg/$$h" || \
	    exit 1; done
	sed -e 's|@PREFIX@|$(PREFIX)|' \
	    -e 's|@LIBDIR@|$(call pcdir,$(LIBDIR))|' \
	    -e 's|@INCLUDEDIR@|$(call pcdir,$(INCLUDEDIR))|' \
	    -e 's|@VERSION@|$(VERSION)|' \
	    -e 's|@CFLAGS@|$(strip $(PC_CFLAGS))|' \
	    -e 's|@LIBS_PRIVATE@|$(strip $(PC_LIBS))|' transreg.pc.in \
	    >"$(DESTDIR)$(PKGCONFIGDIR)/transreg.pc"
	install -m 644 $(MAN_PAGES) "$(DESTDIR)$(MANDIR)/man1"
	install -m 644 $(SCHEMA) "$(DESTDIR)$(DATADIR)/transreg/schema"
	install -m 644 $(SCHEMA_PG) "$(DESTDIR)$(DATADIR)/transreg/schema/pg"
	install -m 644 completion/transreg.bash "$(DESTDIR)$(BASHCOMPDIR)/transreg"

uninstall:
	rm -f "$(DESTDIR)$(BINDIR)/transreg" "$(DESTDIR)$(LIBDIR)/libtransreg.a" \
	    "$(DESTDIR)$(LIBDIR)/transreg/transreg-image.so" \
	    "$(DESTDIR)$(LIBDIR)/transreg/transreg-curl.so" \
	    "$(DESTDIR)$(LIBDIR)/transreg/transreg-pg.so" \
	    "$(DESTDIR)$(LIBDIR)/transreg/transreg-serve.so" \
	    "$(DESTDIR)$(PKGCONFIGDIR)/transreg.pc" \
	    "$(DESTDIR)$(BASHCOMPDIR)/transreg"
	for f in $(notdir $(MAN_PAGES)); do \
	    rm -f "$(DESTDIR)$(MANDIR)/man1/$$f"; done
	for f in $(PUBLIC_HDR); do \
	    rm -f "$(DESTDIR)$(INCLUDEDIR)/transreg/$$f"; done
	for f in $(SCHEMA) $(SCHEMA_PG); do \
	    rm -f "$(DESTDIR)$(DATADIR)/transreg/$$f"; done
	-for d in $(HDR_DIRS); do \
	    rmdir "$(DESTDIR)$(INCLUDEDIR)/transreg/$$d" 2>/dev/null; done; \
	    rmdir "$(DESTDIR)$(INCLUDEDIR)/transreg" \
	    "$(DESTDIR)$(LIBDIR)/transreg" \
	    "$(DESTDIR)$(DATADIR)/transreg/schema/pg" \
	    "$(DESTDIR)$(DATADIR)/transreg/schema" \
	    "$(DESTDIR)$(DATADIR)/transreg" 2>/dev/null; true

clean:
	rm -rf $(BUILD)

.PHONY: all deps check check-pg asan demo bench bench-scale fuzz reliability examples \
    install uninstall clean

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(SERVER_OBJ:.o=.d) \
    $(UNIT_OBJ:.o=.d) $(BUILD)/transreg-image.d \
    $(BUILD)/pic/db/db_pg.d $(BUILD)/pic/common/err.d \
    $(BUILD)/pic/cli/curl_plugin.d
