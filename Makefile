# evadyn — build, test, run, bench, install.
#
#   make            build ./evadyn
#   make run        install missing packages, build, open the explorer
#   make test       install missing packages, build, run every test
#   make bench      print benchmark figures (never a pass/fail on time)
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
           -lsundials_sunlinsoldense $(NCURSES_LIBS) -lpthread -lm
BUILD   ?= build
EVADYN  ?= evadyn

SRCS     = $(wildcard src/*.c)
LIBSRCS  = $(filter-out src/main.c,$(SRCS))
OBJS     = $(SRCS:src/%.c=$(BUILD)/%.o)
LIBOBJS  = $(LIBSRCS:src/%.c=$(BUILD)/%.o)
TESTSRCS = $(wildcard tests/test_*.c)
TESTBINS = $(TESTSRCS:tests/%.c=$(BUILD)/tests/%)
BENCHBIN = $(BUILD)/bench/bench

.PHONY: all deps run test bench clean install uninstall sanitize fuzz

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

$(BUILD)/tests/%: tests/%.c $(BUILD)/libevadyn.a $(wildcard tests/*.h) | $(BUILD)
	@mkdir -p $(BUILD)/tests
	$(CC) $(CFLAGS) -Isrc -o $@ $< $(BUILD)/libevadyn.a -lcmocka $(LDLIBS)

$(BENCHBIN): bench/bench.c $(BUILD)/libevadyn.a | $(BUILD)
	@mkdir -p $(BUILD)/bench
	$(CC) $(CFLAGS) -Isrc -o $@ $< $(BUILD)/libevadyn.a $(LDLIBS)

$(BUILD):
	@mkdir -p $(BUILD)

run: deps $(EVADYN)
	./$(EVADYN) presets/sts63-compliant.eva

test: deps $(EVADYN) $(TESTBINS)
	@EVADYN=$(abspath $(EVADYN)) sh tests/run_tests.sh $(BUILD)/tests

bench: deps $(EVADYN) $(BENCHBIN)
	@$(BENCHBIN)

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

-include $(OBJS:.o=.d)
