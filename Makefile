# resotherm: the quick start is `make demo` and `make test`.
# Both install missing Debian packages (when run as root), configure and build.

BUILD ?= build
MAKEFLAGS += --no-print-directory
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# Debian 12 packages the library, the command and its report need (make demo).
DEB_PACKAGES = g++ cmake make libeigen3-dev libcli11-dev nlohmann-json3-dev \
  libfmt-dev gnuplot-nox libfftw3-dev pkg-config libboost-dev nettle-dev \
  libsoci-dev libsqlite3-dev
# ... and what only the tests and benchmarks need (make test).
# The database tests start their own PostgreSQL server (postgresql: initdb,
# pg_ctl) and skip, saying so, without it.
# The firmware tests also need the Cortex-M4F cross compiler and QEMU to run
# the exported C on the target (tests/firmware/cortex_m4_test.cpp skips
# without them).
# The Python package and its pytest suite need pybind11, Python's headers,
# numpy and pytest (for Debian's /usr/bin/python3); allantools' own suite,
# run against resotherm.allantools, needs scipy; the DataFrame tests, pandas.
TEST_PACKAGES = libgtest-dev libgmock-dev libbenchmark-dev chromium zlib1g-dev poppler-utils \
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm postgresql sqlite3 \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy python3-pandas
PYTHON_PACKAGES = pybind11-dev python3-dev python3-numpy

# ... and what the libFuzzer targets need (make fuzz, make fuzz-ci).
FUZZ_PACKAGES = clang libclang-rt-14-dev

.PHONY: all deps deps-test deps-fuzz install-packages configure build test demo bench clean fuzz fuzz-build fuzz-ci sanitize python

all: build

deps:
	@$(MAKE) install-packages PACKAGES="$(DEB_PACKAGES)"

deps-test:
	@$(MAKE) install-packages PACKAGES="$(DEB_PACKAGES) $(TEST_PACKAGES)"

deps-fuzz:
	@$(MAKE) install-packages PACKAGES="$(DEB_PACKAGES) $(FUZZ_PACKAGES)"

install-packages:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then exit 0; fi; \
	if [ "$$(id -u)" = 0 ]; then \
	  echo "make deps: installing$$missing"; \
	  (apt-get update -qq || true) && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing >/dev/null \
	    || { echo "make deps: apt-get install failed for:$$missing" >&2; exit 1; }; \
	else \
	  echo "make deps: missing Debian packages:$$missing" >&2; \
	  echo "  install them with: sudo apt-get install$$missing" >&2; exit 1; \
	fi

$(BUILD)/CMakeCache.txt:
	@$(MAKE) --no-print-directory deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps-test
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The demo needs the command only: no test or benchmark program is built.
demo: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target resotherm
	$(BUILD)/resotherm demo --out demo-out

# The importable Python package: $(BUILD)/python/resotherm (use it with
# PYTHONPATH=$(BUILD)/python /usr/bin/python3; README.md, Python).
python: deps
	@$(MAKE) install-packages PACKAGES="$(PYTHON_PACKAGES)"
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS) --target resotherm_python

bench: build
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD)

# libFuzzer targets (clang, ASan + UBSan; see docs/fuzzing.md): the CSV
# reader against the scanner, the model reader, the ULog reader, the analysis entry points,
# the command line (every subcommand, in-process), the database URL's redaction.
# Each runs FUZZ_SECONDS from its seed corpus fuzz/corpus/<target>/ (new
# inputs go to $(BUILD)/fuzz/corpus/<target>/). A crash, a sanitizer report
# or a disagreement stops the run with a non-zero status and a crash-* file.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = csv_reader_fuzz model_reader_fuzz ulog_reader_fuzz analysis_fuzz cli_options_fuzz database_url_fuzz
FUZZ_BIN = $(BUILD)/fuzz
# The command-line target links the whole library and app (but main.cpp):
# objects compiled once each (make -j), then linked with the fuzzer runtime.
FUZZ_OBJ_CXX = clang++ -std=c++20 -O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined \
  -Iinclude -I$(FUZZ_BIN)/include -I/usr/include/eigen3 -DBOOST_ALL_NO_LIB
FUZZ_APP_SRC = $(wildcard src/*/*.cpp) $(filter-out apps/resotherm/main.cpp,$(wildcard apps/resotherm/*.cpp))
FUZZ_APP_OBJ = $(patsubst %.cpp,$(FUZZ_BIN)/obj/%.o,$(FUZZ_APP_SRC))
# Per-target libFuzzer flags: the CLI target silences the commands' stderr
# itself, and its inputs are short argument lists.
FUZZ_FLAGS_cli_options_fuzz = -max_len=512 -timeout=60

# Each source is compiled once (coverage + sanitizers, `make -j`), then each
# target links the objects it needs with the fuzzer runtime.
# (io escapes its messages with text/ and formats the ULog reader's with fmt.)
FUZZ_IO_OBJ = $(filter $(FUZZ_BIN)/obj/src/io/% $(FUZZ_BIN)/obj/src/text/%,$(FUZZ_APP_OBJ))
FUZZ_ANALYSIS_OBJ = $(filter $(FUZZ_BIN)/obj/src/analysis/%,$(FUZZ_APP_OBJ)) $(FUZZ_IO_OBJ) \
  $(FUZZ_BIN)/obj/src/workflow/allan_analysis.o $(FUZZ_BIN)/obj/src/workflow/rate_record.o \
  $(FUZZ_BIN)/obj/src/workflow/column_names.o $(FUZZ_BIN)/obj/src/workflow/log_record.o \
  $(FUZZ_BIN)/obj/src/workflow/ulog_topic.o $(FUZZ_BIN)/obj/src/workflow/topic_option.o \
  $(FUZZ_BIN)/obj/src/workflow/px4_rate_units.o $(FUZZ_BIN)/obj/src/workflow/topic_csv.o \
  $(FUZZ_BIN)/obj/src/workflow/rate_input.o
FUZZ_LINK = $(FUZZ_OBJ_CXX) -fsanitize=fuzzer

fuzz-build: $(addprefix $(FUZZ_BIN)/,$(FUZZ_TARGETS))

$(FUZZ_BIN)/csv_reader_fuzz: fuzz/csv_reader_fuzz.cpp $(FUZZ_IO_OBJ)
	$(FUZZ_LINK) $^ -lfmt -lnettle -lpthread -o $@

$(FUZZ_BIN)/model_reader_fuzz: fuzz/model_reader_fuzz.cpp $(FUZZ_IO_OBJ)
	$(FUZZ_LINK) $^ -lfmt -lnettle -lpthread -o $@

$(FUZZ_BIN)/ulog_reader_fuzz: fuzz/ulog_reader_fuzz.cpp $(FUZZ_IO_OBJ)
	$(FUZZ_LINK) $^ -lfmt -lnettle -lpthread -o $@

$(FUZZ_BIN)/analysis_fuzz: fuzz/analysis_fuzz.cpp $(FUZZ_ANALYSIS_OBJ)
	$(FUZZ_LINK) $^ -lfftw3 -lfmt -lnettle -lpthread -o $@

$(FUZZ_BIN)/database_url_fuzz: fuzz/database_url_fuzz.cpp $(FUZZ_BIN)/obj/src/db/database_url.o
	$(FUZZ_LINK) $^ -o $@

$(FUZZ_BIN)/include/resotherm/version.hpp: cmake/version.hpp.in CMakeLists.txt
	mkdir -p $(@D)
	v=$$(sed -n 's/^project(resotherm VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt); \
	sed -e "s/@PROJECT_VERSION_MAJOR@/$${v%%.*}/" -e "s/@PROJECT_VERSION_MINOR@/$$(echo $$v | cut -d. -f2)/" \
	  -e "s/@PROJECT_VERSION_PATCH@/$${v##*.}/" -e "s/@PROJECT_VERSION@/$$v/" $< > $@

$(FUZZ_BIN)/obj/%.o: %.cpp $(FUZZ_BIN)/include/resotherm/version.hpp
	@mkdir -p $(@D)
	$(FUZZ_OBJ_CXX) $(FUZZ_OBJ_EXTRA) -MMD -MP -c $< -o $@
# SOCI's shared libraries do not export the typeinfo UBSan's vptr check needs.
$(FUZZ_BIN)/obj/src/db/soci_store.o: FUZZ_OBJ_EXTRA = -fno-sanitize=vptr
-include $(FUZZ_APP_OBJ:.o=.d)

$(FUZZ_BIN)/cli_options_fuzz: fuzz/cli_options_fuzz.cpp $(FUZZ_APP_OBJ)
	$(FUZZ_LINK) $^ -lsoci_sqlite3 -lsoci_core -lfftw3 -lfmt -lnettle -lpthread -o $@

fuzz: deps-fuzz
	$(MAKE) -j $(JOBS) fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BIN)/corpus/$$t; \
	  echo "== $$t for $(FUZZ_SECONDS) s"; \
	  flags='$(FUZZ_FLAGS_cli_options_fuzz)'; [ $$t = cli_options_fuzz ] || flags=-max_len=4096; \
	  (cd $(FUZZ_BIN) && ./$$t -max_total_time=$(FUZZ_SECONDS) $$flags $(FUZZ_EXTRA) -print_final_stats=1 \
	    -artifact_prefix=$(CURDIR)/$(FUZZ_BIN)/ \
	    $(CURDIR)/$(FUZZ_BIN)/corpus/$$t $(CURDIR)/fuzz/corpus/$$t) || exit 1; \
	done

# CI: every target for 30 s from a fixed seed (a run that fails in CI fails
# the same way by hand); about 9 minutes with the build on 2 idle cores.
fuzz-ci:
	$(MAKE) fuzz FUZZ_SECONDS=30 FUZZ_EXTRA=-seed=1

# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer, GCC
# (in CI: .ci/run; time and cost in docs/fuzzing.md). UB stops the test that
# hits it. Built: the library and command at -O1 (the instrumented tests stay
# fast) with line tables only (-g1: file:line in every report, a third less
# compile time than -g), the test programs at -O0 (their own code is not what
# is tested; half the compile time). GCC, not clang: clang compiles a third
# faster but skips the AVX-512F/AVX2 clones of the analysis loops
# (analysis/target_clones.hpp) that the GCC build runs. Not built: benchmarks,
# and the Python package (an ASan-built extension cannot load into Debian's
# uninstrumented python3; the pytest suite runs in `make test`).
# Not run here (`make test` runs them): tests whose work is done by programs
# outside the build, which the sanitizers do not instrument:
#   package.*       build examples and a parent project against the installed
#                   library; a program outside the build cannot link the
#                   instrumented library without the sanitizer flags.
#   ReportInBrowser.* Chromium rendering the report; the reports themselves
#                   are written by the instrumented command in the report
#                   tests that are run (report_command, report_capabilities).
#   CortexM4.*      arm-none-eabi-gcc and QEMU compiling and running the
#                   exported C; the export is run instrumented by the other
#                   firmware tests.
# The PostgreSQL tests are run: their server is outside, but the store, its
# queries and the URL handling they drive are resotherm's.
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
SANITIZE_EXCLUDE = ^package\.|^ReportInBrowser\.|^CortexM4\.
sanitize: deps-test
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
	  -DRESOTHERM_TEST_CXX_FLAGS=-O0 -DRESOTHERM_BUILD_BENCH=OFF -DRESOTHERM_BUILD_PYTHON=OFF \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)"
	cmake --build $(BUILD)-asan -j $(JOBS)
	cd $(BUILD)-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 ctest --output-on-failure -j $(JOBS) \
	  -E '$(SANITIZE_EXCLUDE)'
