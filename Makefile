# msyn — muscle-synergy control for ODE.
#   make              library (static + shared) and the msyn CLI into build/
#   make test         build and run every test (cmocka), and two programs built
#                     against a staged install (C11 and C++17)
#   make demo         the main job on the bundled data, output under out/ (and its 3-D view.html)
#   make bench        benchmarks, figures in build/bench.json
#   make install PREFIX=/usr/local
#   make SANITIZE=1 test   the same tests under ASan + UBSan (objects in build/san/)
#   make TSAN=1 test   the same tests under ThreadSanitizer (objects in build/tsan/)
#   make MPI=1         also build/msyn-mpi (OpenMPI's mpicc); make MPI=1 test-mpi runs
#                     its tests under mpirun -np 3
#   make fuzz         libFuzzer harnesses (clang, ASan + UBSan), FUZZ_SECONDS each
#   make valgrind     msyn demo and msyn simulate under valgrind --leak-check=full
#   make clean
# Missing Debian packages are installed by the targets themselves when run as
# root, otherwise the exact apt-get command is printed and make stops.

PKGS     := libode-dev libnlopt-dev libccd-dev libcmocka-dev pkg-config \
            libopenblas-dev liblapacke-dev libjson-c-dev libcairo2-dev \
            libplplot-dev plplot-driver-cairo libgif-dev python3
PC_LIBS  := ode nlopt ccd cmocka lapacke openblas json-c cairo plplot

PREFIX   ?= /usr/local
# The version is the one models/msyn.h declares; the SONAME carries its major.
version_part = $(shell sed -n 's/^\#define MSYN_VERSION_$(1) \([0-9]*\)$$/\1/p' models/msyn.h)
SOVER    := $(call version_part,MAJOR)
VERSION  := $(SOVER).$(call version_part,MINOR).$(call version_part,PATCH)
BUILD    := build
ifeq ($(SANITIZE),1)
BUILD    := build/san
SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
endif

# ThreadSanitizer (make TSAN=1 test): the library, CLI and tests instrumented;
# tests/tsan.supp silences reports inside third-party libraries only.
ifeq ($(TSAN),1)
BUILD    := build/tsan
SANFLAGS := -fsanitize=thread -fno-omit-frame-pointer
export TSAN_OPTIONS := suppressions=$(CURDIR)/tests/tsan.supp halt_on_error=1 second_deadlock_stack=1
# OpenBLAS's spinning worker threads (uninstrumented, so TSan sees nothing in
# them) make the NMF tests ~30x slower under TSan: one BLAS thread.
export OPENBLAS_NUM_THREADS := 1
endif

CC       ?= cc
# Fuzzing (make fuzz sets FUZZ=1): clang, library instrumented for libFuzzer.
ifeq ($(FUZZ),1)
BUILD    := build/fuzz
CC       := clang
SANFLAGS := -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer \
            -fno-sanitize-recover=undefined
endif
OPT      ?= -O2
WARN     := -std=c11 -Wall -Wextra -Wpedantic -Wmissing-prototypes -Werror=implicit-function-declaration
CFLAGS   += $(OPT) -g -fPIC -fvisibility=hidden $(WARN) -D_DEFAULT_SOURCE $(SANFLAGS) \
            -Icore -Iplugin -Imodels -Idemos
LDFLAGS  += $(SANFLAGS)

LIB_SRC  := $(wildcard core/*.c plugin/*.c models/*.c)
CLI_SRC  := $(wildcard demos/*.c)
TEST_SRC := $(wildcard tests/test_*.c)
BENCH_SRC:= $(wildcard tests/bench/*.c)
HEADERS  := $(wildcard core/*.h plugin/*.h models/*.h)
# The installed API: every library header but the CLI's file helpers, which
# stay internal (not installed, hidden in libmsyn.so). models/msyn.h includes all.
INTERNAL_HEADERS := core/atomic_write.h core/csv_table.h core/text_file.h plugin/json_file.h \
                    plugin/file_bundle.h plugin/throw_atlas_internal.h
PUBLIC_HEADERS := $(filter-out $(INTERNAL_HEADERS),$(HEADERS))

LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
CLI_LIB_OBJ := $(filter-out $(BUILD)/obj/demos/msyn.o,$(CLI_OBJ))
TESTS    := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH    := $(BUILD)/bench/bench
INSTALLED:= $(BUILD)/installed/embed $(BUILD)/installed/api_cpp $(BUILD)/installed/game

.PHONY: all deps test demo demo-real bench install clean data fuzz fuzz-run valgrind test-mpi FORCE
.SECONDARY: # keep test objects between runs
all: $(BUILD)/libmsyn.a $(BUILD)/libmsyn.so $(BUILD)/msyn

# --- Debian packages ------------------------------------------------------
# Compile and link flags come from pkg-config once the packages are present;
# the flags file is a make include, so it is (re)made before anything else.
ifeq ($(filter clean,$(MAKECMDGOALS)),)
-include $(BUILD)/flags.mk
endif

# Debian packages present, else installed (as root) or the apt-get line printed.
# $(call need_pkgs,PKG ...)
need_pkgs = missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "msyn: installing Debian packages:$$missing"; \
	    DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null || exit 1; \
	  else \
	    echo "msyn: missing Debian packages. Run:"; \
	    echo "  sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi


$(BUILD)/flags.mk: Makefile
	@$(call need_pkgs,$(PKGS))
	@mkdir -p $(BUILD)
	@echo "PKG_CFLAGS := $$(pkg-config --cflags $(PC_LIBS))" > $@.tmp
	@echo "PKG_LIBS := $$(pkg-config --libs $(PC_LIBS)) -lgif -lm" >> $@.tmp
	@mv $@.tmp $@

deps: $(BUILD)/flags.mk

# --- library and CLI ------------------------------------------------------
$(BUILD)/obj/%.o: %.c $(HEADERS) $(wildcard demos/*.h) | $(BUILD)/flags.mk
	@mkdir -p $(dir $@)
	@echo "  CC      $<"
	@$(CC) $(CFLAGS) $(PKG_CFLAGS) -c $< -o $@

$(BUILD)/libmsyn.a: $(LIB_OBJ)
	@rm -f $@
	@echo "  AR      $@"
	@ar rcs $@ $^

# libmsyn.so.VERSION with SONAME libmsyn.so.SOVER; libmsyn.so links to it.
$(BUILD)/libmsyn.so: $(LIB_OBJ)
	@echo "  LD      $@"
	@$(CC) -shared -Wl,-soname,libmsyn.so.$(SOVER) $(LDFLAGS) -o $@.$(VERSION) $^ $(PKG_LIBS)
	@ln -sf libmsyn.so.$(VERSION) $@.$(SOVER)
	@ln -sf libmsyn.so.$(VERSION) $@

# The library looks for installed data in PREFIX/share/msyn (core/data_path.h):
# rebuilt when PREFIX changes.
$(BUILD)/prefix.txt: FORCE
	@mkdir -p $(BUILD)
	@echo '$(PREFIX)' | cmp -s - $@ || echo '$(PREFIX)' > $@
$(BUILD)/obj/core/data_path.o: $(BUILD)/prefix.txt
$(BUILD)/obj/core/data_path.o: CFLAGS += -DMSYN_DATADIR='"$(PREFIX)/share/msyn"'
FORCE:

$(BUILD)/msyn: $(CLI_OBJ) $(BUILD)/libmsyn.a
	@echo "  LD      $@"
	@$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(BUILD)/libmsyn.a $(PKG_LIBS)

# --- tests ----------------------------------------------------------------
# Each tests/test_X.c is one program; tests may use the CLI's helpers too.
$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(BUILD)/libmsyn.a $(CLI_LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD      $@"
	@$(CC) $(LDFLAGS) -o $@ $< $(CLI_LIB_OBJ) $(BUILD)/libmsyn.a $(PKG_LIBS)

# The glTF export and 3-D viewer test (tests/browser/view.sh) needs Node, npm and
# Debian's chromium; it runs in the plain build only (not under the sanitizers).
BROWSER_TEST := $(if $(SANFLAGS),,tests/browser/view.sh)
NODE_DIR := $(abspath $(BUILD))/node

test: $(TESTS) $(BUILD)/msyn $(INSTALLED) $(if $(BROWSER_TEST),$(NODE_DIR)/installed)
	@MSYN=$(BUILD)/msyn STAGE_BIN=$(STAGE)$(PREFIX)/bin NODE_DIR=$(NODE_DIR) \
	  GAME=$(BUILD)/installed/game VIEW_OUT=$(abspath $(BUILD))/view_test \
	  $(if $(SANFLAGS),MSYN_SANITIZED=1) \
	  sh tests/run.sh $(TESTS) $(INSTALLED) tests/installed/cli_elsewhere.sh \
	  tests/installed/game_quickstep.sh $(BROWSER_TEST)

# gltf-validator and puppeteer-core as the committed lock file pins them.
$(NODE_DIR)/installed: tests/browser/package.json tests/browser/package-lock.json
	@$(call need_pkgs,chromium)
	@command -v npm >/dev/null 2>&1 || { $(call need_pkgs,nodejs npm); }
	@mkdir -p $(NODE_DIR)
	@cp tests/browser/package.json tests/browser/package-lock.json $(NODE_DIR)/
	@echo "  NPM     $(NODE_DIR) (gltf-validator, puppeteer-core)"
	@npm ci --prefix $(NODE_DIR) --no-audit --no-fund --loglevel=error >/dev/null
	@touch $@

# --- demo, bench, data ----------------------------------------------------
demo: $(BUILD)/msyn
	$(BUILD)/msyn demo --out out/demo
	$(BUILD)/msyn view out/demo --out out/demo/view.html

# The pipeline on the bundled real recording (a box lift, C3D): out/demo-real.
demo-real: $(BUILD)/msyn
	$(BUILD)/msyn demo --real --out out/demo-real

$(BENCH): $(BENCH_SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/libmsyn.a $(CLI_LIB_OBJ)
	@mkdir -p $(dir $@)
	@echo "  LD      $@"
	@$(CC) $(LDFLAGS) -o $@ $(BENCH_SRC:%.c=$(BUILD)/obj/%.o) $(CLI_LIB_OBJ) $(BUILD)/libmsyn.a $(PKG_LIBS)

# The bundled recorded twin (seed 1) and the throw atlas of its throw,
# regenerated bit-identically (the atlas is the same for any thread count).
data: $(BUILD)/msyn
	$(BUILD)/msyn twin --seed 1 --out models/data/twin
	$(BUILD)/msyn atlas --from-twin --threads 2 --out models/data/throw_atlas.json

bench: $(BENCH)
	$(BENCH) --json $(BUILD)/bench.json --cflags "$(OPT) $(SANFLAGS)"

# --- MPI (make MPI=1) ----------------------------------------------------
# build/msyn-mpi: the CLI's batch over MPI ranks (plugin/mpi/, demos/mpi/),
# compiled with mpicc; the library and the rest of the CLI are the plain build's.
# OpenMPI comes from Debian, checked (and installed as root) only here.
MPI_PKGS := libopenmpi-dev openmpi-bin
MPICC    ?= mpicc
MPI_SRC  := $(wildcard plugin/mpi/*.c demos/mpi/*.c)
MPI_OBJ  := $(MPI_SRC:%.c=$(BUILD)/obj/%.o)
ifeq ($(MPI),1)
all: $(BUILD)/msyn-mpi
endif

$(BUILD)/mpi.stamp:
	@$(call need_pkgs,$(MPI_PKGS))
	@mkdir -p $(BUILD) && touch $@

$(BUILD)/obj/plugin/mpi/%.o $(BUILD)/obj/demos/mpi/%.o: CFLAGS += -Iplugin/mpi
$(BUILD)/obj/plugin/mpi/%.o: plugin/mpi/%.c $(wildcard plugin/mpi/*.h) $(HEADERS) | $(BUILD)/mpi.stamp $(BUILD)/flags.mk
	@mkdir -p $(dir $@)
	@echo "  MPICC   $<"
	@$(MPICC) $(CFLAGS) $(PKG_CFLAGS) -c $< -o $@
$(BUILD)/obj/demos/mpi/%.o: demos/mpi/%.c $(wildcard plugin/mpi/*.h) $(HEADERS) $(wildcard demos/*.h) | $(BUILD)/mpi.stamp $(BUILD)/flags.mk
	@mkdir -p $(dir $@)
	@echo "  MPICC   $<"
	@$(MPICC) $(CFLAGS) $(PKG_CFLAGS) -c $< -o $@

$(BUILD)/msyn-mpi: $(MPI_OBJ) $(CLI_LIB_OBJ) $(BUILD)/libmsyn.a
	@echo "  LD      $@"
	@$(MPICC) $(LDFLAGS) -o $@ $(MPI_OBJ) $(CLI_LIB_OBJ) $(BUILD)/libmsyn.a $(PKG_LIBS)

# The MPI tests: serial, --threads 2 and mpirun -np 3 outputs byte-identical
# (timings aside); a worker killed mid-run is reported and its job re-issued.
$(BUILD)/tests/mpi/test_mpi: tests/mpi/test_mpi.c tests/batch_outputs.h tests/test_cli.h | $(BUILD)/flags.mk
	@mkdir -p $(dir $@)
	@echo "  LD      $@"
	@$(CC) $(CFLAGS) $(PKG_CFLAGS) -Itests -o $@ $< $(LDFLAGS) $(PKG_LIBS)
test-mpi: $(BUILD)/msyn-mpi $(BUILD)/msyn $(BUILD)/tests/mpi/test_mpi
	@MSYN=$(BUILD)/msyn MSYN_MPI=$(BUILD)/msyn-mpi sh tests/run.sh $(BUILD)/tests/mpi/test_mpi

# --- fuzzing and valgrind -------------------------------------------------
# Tools only these targets need are checked (and installed as root) here, the
# same way as the build's packages, so the default build does not need them.

FUZZ_SECONDS ?= 30
FUZZ_NAMES   := $(patsubst tests/fuzz/fuzz_%.c,%,$(wildcard tests/fuzz/fuzz_*.c))
FUZZ_BINS    := $(FUZZ_NAMES:%=build/fuzz/bin/fuzz_%)

# Each harness runs FUZZ_SECONDS on its seeds (tests/fuzz/corpus/NAME, read only)
# plus what it found before (build/fuzz/corpus/NAME); a crash, sanitizer report,
# leak or hang (> 10 s on one input) stops make with the input in build/fuzz/artifacts/.
fuzz:
	@$(call need_pkgs,clang libclang-rt-dev)
	@$(MAKE) --no-print-directory FUZZ=1 fuzz-run

fuzz-run: $(FUZZ_BINS)
	@for f in $(FUZZ_NAMES); do \
	  mkdir -p build/fuzz/corpus/$$f build/fuzz/artifacts; \
	  echo "  FUZZ    $$f ($(FUZZ_SECONDS) s)"; \
	  build/fuzz/bin/fuzz_$$f -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/$$f- \
	    build/fuzz/corpus/$$f tests/fuzz/corpus/$$f > build/fuzz/$$f.log 2>&1 \
	    || { tail -n 60 build/fuzz/$$f.log; echo "fuzz: $$f failed (log build/fuzz/$$f.log)"; exit 1; }; \
	  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' build/fuzz/$$f.log | tr '\n' ' '; echo; \
	done

build/fuzz/bin/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz.h $(BUILD)/libmsyn.a | $(BUILD)/flags.mk
	@mkdir -p $(dir $@)
	@echo "  LD      $@"
	@$(CC) $(CFLAGS) $(PKG_CFLAGS) -Itests/fuzz -fsanitize=fuzzer -o $@ $< $(BUILD)/libmsyn.a \
	  $(LDFLAGS) $(PKG_LIBS)

valgrind: $(BUILD)/msyn
	@$(call need_pkgs,valgrind)
	@MSYN=$(BUILD)/msyn sh tests/valgrind.sh

# --- install --------------------------------------------------------------
# Headers in PREFIX/include/msyn (#include <msyn/msyn.h>), the libraries, the
# CLI, msyn.pc, and the bundled data in PREFIX/share/msyn.
install: $(BUILD)/libmsyn.a $(BUILD)/libmsyn.so $(BUILD)/msyn
	@echo "  INSTALL $(DESTDIR)$(PREFIX)"
	@install -d $(DESTDIR)$(PREFIX)/include/msyn $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	  $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/msyn
	@install -m 644 $(PUBLIC_HEADERS) $(DESTDIR)$(PREFIX)/include/msyn/
	@install -m 644 $(BUILD)/libmsyn.a $(DESTDIR)$(PREFIX)/lib/
	@install -m 755 $(BUILD)/libmsyn.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/
	@ln -sf libmsyn.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libmsyn.so.$(SOVER)
	@ln -sf libmsyn.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libmsyn.so
	@install -m 755 $(BUILD)/msyn $(DESTDIR)$(PREFIX)/bin/
	@cp -R models/data/. $(DESTDIR)$(PREFIX)/share/msyn/
	@printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$${prefix}/lib' 'includedir=$${prefix}/include' \
	  'datadir=$${prefix}/share/msyn' '' \
	  'Name: msyn' 'Description: Muscle-synergy control of ODE rigid-body characters' 'Version: $(VERSION)' \
	  'Requires: ode nlopt' 'Requires.private: lapacke openblas json-c' \
	  'Libs: -L$${libdir} -lmsyn -lm' 'Cflags: -I$${includedir}' \
	  > $(DESTDIR)$(PREFIX)/lib/pkgconfig/msyn.pc

# A C11 and a C++17 program built against a staged install (DESTDIR) with only
# <msyn/msyn.h> and pkg-config, linked to libmsyn.so: what a game sees.
STAGE := $(abspath $(BUILD))/stage
STAGE_PC = PKG_CONFIG_PATH=$(STAGE)$(PREFIX)/lib/pkgconfig pkg-config \
	  --define-variable=prefix=$(STAGE)$(PREFIX)
$(BUILD)/stage.stamp: $(BUILD)/libmsyn.a $(BUILD)/libmsyn.so $(BUILD)/msyn $(PUBLIC_HEADERS) \
                      $(wildcard models/data/*/*) Makefile
	@rm -rf $(STAGE)
	@$(MAKE) --no-print-directory install DESTDIR=$(STAGE) >/dev/null
	@touch $@
$(BUILD)/installed/embed: demos/embed/embed.c $(BUILD)/stage.stamp
	@mkdir -p $(dir $@)
	@echo "  CC      $@ (installed, C11)"
	@$(CC) -std=c11 -Wall -Wextra -Wpedantic -Werror $(SANFLAGS) -o $@ $< \
	  $$($(STAGE_PC) --cflags --libs msyn) -Wl,-rpath,$(STAGE)$(PREFIX)/lib
# The game example: four characters in a y-up world of its own (cairo for its picture).
$(BUILD)/installed/game: demos/game/game.c $(BUILD)/stage.stamp
	@mkdir -p $(dir $@)
	@echo "  CC      $@ (installed, C11)"
	@$(CC) -std=c11 -Wall -Wextra -Wpedantic -Werror $(SANFLAGS) -o $@ $< \
	  $$($(STAGE_PC) --cflags --libs msyn) $$(pkg-config --cflags --libs cairo) -lm \
	  -Wl,-rpath,$(STAGE)$(PREFIX)/lib
$(BUILD)/installed/api_cpp: tests/installed/api_cpp.cpp $(BUILD)/stage.stamp
	@mkdir -p $(dir $@)
	@echo "  CXX     $@ (installed, C++17)"
	@g++ -std=c++17 -Wall -Wextra -Wpedantic -Werror $(SANFLAGS) -o $@ $< \
	  $$($(STAGE_PC) --cflags --libs msyn) -Wl,-rpath,$(STAGE)$(PREFIX)/lib

clean:
	rm -rf build out
