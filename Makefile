# evadyn — build, test, run, bench, install.
#
#   make            build ./evadyn
#   make run        install missing packages, build, open the explorer
#   make test       install missing packages, build, run every test
#   make bench      print benchmark figures (never a pass/fail on time)
#   make test-cluster  the sweep on a one-node Slurm cluster started for the test
#                   (root; Debian slurm-wlm and munge, installed if missing)
#   make install    PREFIX=/usr/local DESTDIR= (binary, man page, presets)

PREFIX  ?= /usr/local
DESTDIR ?=
BINDIR   = $(PREFIX)/bin
MANDIR   = $(PREFIX)/share/man/man1
DATADIR  = $(PREFIX)/share/evadyn

CC      ?= cc
OPT     ?= -O2
WARN     = -Wall -Wextra -Wshadow -Wmissing-prototypes -Wstrict-prototypes
ifneq ($(CI),)
WARN    += -Werror
endif
NCURSES_CFLAGS := $(shell pkg-config --cflags ncursesw 2>/dev/null)
NCURSES_LIBS   := $(shell pkg-config --libs ncursesw 2>/dev/null || echo -lncursesw)
CFLAGS  ?= $(OPT) -g
CFLAGS  += -std=c11 -D_DEFAULT_SOURCE $(WARN) $(NCURSES_CFLAGS) \
           -DEVA_DATADIR='"$(DATADIR)"' $(EXTRA_CFLAGS)
LDLIBS   = -lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense \
           -lsundials_sunlinsoldense -lnettle -lsleef $(NCURSES_LIBS) -lpthread -lm
BUILD   ?= build
EVADYN  ?= evadyn

SRCS     = $(wildcard src/*.c)
LIBSRCS  = $(filter-out src/main.c,$(SRCS))
OBJS     = $(SRCS:src/%.c=$(BUILD)/%.o)
LIBOBJS  = $(LIBSRCS:src/%.c=$(BUILD)/%.o)
TESTSRCS = $(wildcard tests/test_*.c)
TESTBINS = $(TESTSRCS:tests/%.c=$(BUILD)/tests/%)
# Test helpers (tests/*.c that are not test_*.c, e.g. json_read.c): one
# library every test binary links, so a test uses a helper by its header.
HELPSRCS = $(filter-out $(TESTSRCS),$(wildcard tests/*.c))
HELPOBJS = $(HELPSRCS:tests/%.c=$(BUILD)/testhelp/%.o)
HELPLIB  = $(BUILD)/libtesthelp.a
BENCHBIN = $(BUILD)/bench/bench
# bench: the "before" of the speed figures (issues 11 and 17): the old
# tree's binary, and its sources for bench_id (git history needed)
OLD     ?= /work/baseline/evadyn-old
OLDREV  ?= 4ca36e2
OLD_ID_SRCS = sdfile fileio model kinematics dynamics diag

.PHONY: all deps run test test-cluster bench clean install uninstall sanitize fuzz

all: $(EVADYN)

deps:
	@sh .ci/install-deps

$(EVADYN): $(OBJS)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(OBJS) $(LDLIBS)

$(BUILD)/libevadyn.a: $(LIBOBJS)
	@rm -f $@
	ar rcs $@ $(LIBOBJS)

$(BUILD)/%.o: src/%.c $(wildcard src/*.h) | $(BUILD)
	$(CC) $(CFLAGS) -MMD -c -o $@ $<

$(BUILD)/testhelp/%.o: tests/%.c $(wildcard tests/*.h) $(wildcard src/*.h) | $(BUILD)
	@mkdir -p $(BUILD)/testhelp
	$(CC) $(CFLAGS) -Isrc -c -o $@ $<

$(HELPLIB): $(HELPOBJS)
	@rm -f $@
	ar rcs $@ $(HELPOBJS)

$(BUILD)/tests/%: tests/%.c $(BUILD)/libevadyn.a $(HELPLIB) $(wildcard tests/*.h) | $(BUILD)
	@mkdir -p $(BUILD)/tests
	$(CC) $(CFLAGS) -Isrc -o $@ $< $(HELPLIB) $(BUILD)/libevadyn.a -lcmocka $(LDLIBS)

$(BENCHBIN): bench/bench.c bench/bench_util.h $(BUILD)/libevadyn.a | $(BUILD)
	@mkdir -p $(BUILD)/bench
	$(CC) $(CFLAGS) -Isrc -o $@ $< $(BUILD)/libevadyn.a $(LDLIBS)

# bench_id.c built twice: on this tree, and on the sources of OLDREV
$(BUILD)/bench/id-new: bench/bench_id.c bench/bench_util.h $(BUILD)/libevadyn.a | $(BUILD)
	@mkdir -p $(BUILD)/bench
	$(CC) $(CFLAGS) -Isrc -o $@ $< $(BUILD)/libevadyn.a $(LDLIBS)

$(BUILD)/bench/id-old: bench/bench_id.c bench/bench_util.h | $(BUILD)
	@rm -rf $(BUILD)/bench/old-src && mkdir -p $(BUILD)/bench/old-src
	@git archive $(OLDREV) src | tar -x -C $(BUILD)/bench/old-src
	$(CC) $(OPT) -std=c11 -D_DEFAULT_SOURCE -I$(BUILD)/bench/old-src/src -o $@ $< \
	    $(OLD_ID_SRCS:%=$(BUILD)/bench/old-src/src/%.c) -lm

$(BUILD):
	@mkdir -p $(BUILD)

run: deps $(EVADYN)
	./$(EVADYN) presets/sts63-compliant.eva

test: deps $(EVADYN) $(TESTBINS)
	@EVADYN=$(abspath $(EVADYN)) sh tests/run_tests.sh $(abspath $(BUILD)/tests) $(T)

test-cluster: $(EVADYN)
	@EVADYN_EXTRA_PKGS="slurm-wlm munge $(EVADYN_EXTRA_PKGS)" sh .ci/install-deps
	@EVADYN=$(abspath $(EVADYN)) timeout -k 10 240 sh tests/cluster/e2e_slurm.sh

bench: deps $(EVADYN) $(BENCHBIN) $(BUILD)/bench/id-new
	@$(MAKE) --no-print-directory $(BUILD)/bench/id-old 2>/dev/null || \
	    echo "bench: the sources of $(OLDREV) are not in git here: no old dyn_inverse figure"
	@$(BENCHBIN) --evadyn ./$(EVADYN) --old "$(OLD)" --id-new $(BUILD)/bench/id-new \
	    --id-old $(BUILD)/bench/id-old

clean:
	rm -rf $(BUILD) build-* evadyn

install: $(EVADYN)
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR) $(DESTDIR)$(DATADIR)
	install -m 755 $(EVADYN) $(DESTDIR)$(BINDIR)/evadyn
	install -m 644 man/evadyn.1 $(DESTDIR)$(MANDIR)/evadyn.1
	install -m 644 presets/*.sd presets/*.eva $(DESTDIR)$(DATADIR)/

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/evadyn $(DESTDIR)$(MANDIR)/evadyn.1
	rm -rf $(DESTDIR)$(DATADIR)

# ---- hostile input: sanitizers and fuzzing (issue #6) -------------------
#   make sanitize   everything with ASan+UBSan in build-san/, whole test suite
#   make fuzz       libFuzzer harnesses (clang) in build-fuzz/, each run for
#                   FUZZ_SECONDS; crashes land in build-fuzz/crash-NAME-*
.PHONY: sanitize-bins fuzz-bins
SAN_BUILD    ?= build-san
SAN_FLAGS     = -fsanitize=address,undefined -fno-omit-frame-pointer \
                -fno-sanitize-recover=all
# Reports go to files as well as changing the exit status (86), so that a
# test that expects a failure status cannot hide one.
SAN_LOG       = $(abspath $(SAN_BUILD))/san-report
SAN_ENV       = ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:exitcode=86:log_path=$(SAN_LOG) \
                UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86:log_path=$(SAN_LOG) \
                EVADYN_SANITIZE=1
FUZZ_BUILD   ?= build-fuzz
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_NAMES    = sdfile scenario script sweep_merge
FUZZ_MAXLEN_sdfile   = 4096
FUZZ_MAXLEN_scenario = 4096
FUZZ_MAXLEN_script   = 2048
FUZZ_MAXLEN_sweep_merge = 8192
FUZZ_OPTS    ?=

sanitize: deps
	@$(MAKE) --no-print-directory BUILD=$(SAN_BUILD) EVADYN=$(SAN_BUILD)/evadyn OPT=-O1 \
	    EXTRA_CFLAGS="$(SAN_FLAGS)" LDFLAGS="$(SAN_FLAGS)" sanitize-bins
	@rm -f $(SAN_LOG).*
	@$(SAN_ENV) EVADYN=$(abspath $(SAN_BUILD)/evadyn) sh tests/run_tests.sh $(abspath $(SAN_BUILD)/tests) $(T); \
	    rc=$$?; if ls $(SAN_LOG).* >/dev/null 2>&1; then cat $(SAN_LOG).*; \
	    echo "sanitize: FAILED, sanitizer reports above ($(SAN_LOG).*)"; exit 1; fi; exit $$rc

sanitize-bins: $(EVADYN) $(TESTBINS)

fuzz:
	@EVADYN_EXTRA_PKGS="clang libclang-rt-14-dev $(EVADYN_EXTRA_PKGS)" sh .ci/install-deps
	@$(MAKE) --no-print-directory CC=$(FUZZ_CC) BUILD=$(FUZZ_BUILD) OPT=-O1 \
	    EXTRA_CFLAGS="-fsanitize=fuzzer-no-link $(SAN_FLAGS)" fuzz-bins
	@for n in $(FUZZ_NAMES); do \
	    case $$n in sdfile) len=$(FUZZ_MAXLEN_sdfile);; scenario) len=$(FUZZ_MAXLEN_scenario);; \
	        sweep_merge) len=$(FUZZ_MAXLEN_sweep_merge);; *) len=$(FUZZ_MAXLEN_script);; esac; \
	    mkdir -p $(FUZZ_BUILD)/corpus-$$n; \
	    echo "fuzz $$n: $(FUZZ_SECONDS) s, max_len $$len"; \
	    $(FUZZ_BUILD)/fuzz_$$n -max_total_time=$(FUZZ_SECONDS) -max_len=$$len -timeout=20 \
	        -rss_limit_mb=2048 -print_final_stats=1 -dict=fuzz/$$n.dict \
	        -artifact_prefix=$(FUZZ_BUILD)/crash-$$n- $(FUZZ_OPTS) \
	        $(FUZZ_BUILD)/corpus-$$n fuzz/corpus/$$n $$(ls -d tests/fuzz-regress/$$n 2>/dev/null) \
	        2>$(FUZZ_BUILD)/fuzz-$$n.log || { tail -60 $(FUZZ_BUILD)/fuzz-$$n.log; \
	        echo "fuzz $$n: FAILED; add the crash input to tests/fuzz-regress/$$n/"; exit 1; }; \
	    grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)|cov:' \
	        $(FUZZ_BUILD)/fuzz-$$n.log | tail -4; \
	done

fuzz-bins: $(FUZZ_NAMES:%=$(BUILD)/fuzz_%)

$(BUILD)/fuzz_%: fuzz/fuzz_main.c fuzz/fuzz_targets.h $(BUILD)/libevadyn.a
	$(CC) $(CFLAGS) -fsanitize=fuzzer -DFUZZ_TARGET=ft_$* -Isrc -o $@ $< $(BUILD)/libevadyn.a $(LDLIBS)

# The replay test shares the harnesses' entry points.
$(BUILD)/tests/test_fuzz_regress: fuzz/fuzz_targets.h

-include $(OBJS:.o=.d)
