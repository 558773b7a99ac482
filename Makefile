# photorod: header-only library; this builds the tests, examples and benchmarks.
#   make            everything under build/
#   make test       the test runner in double, float, and double under ASan+UBSan,
#                   plus compile checks of the header (C++, clang, float promotion)
#   make bench      build and run the benchmarks (prints tables for bench/RESULTS.md)
#   make OPENMP=1   build with OpenMP (optional; everything works without it)
CC      ?= cc
CFLAGS  ?= -O2
WARN    := -std=c99 -Wall -Wextra -pedantic -Werror
LDLIBS  := -lm
BUILD   := build
ifeq ($(OPENMP),1)
  OMPFLAGS := -fopenmp
endif

EXAMPLES := $(patsubst examples/%.c,$(BUILD)/%,$(wildcard examples/*.c))
BENCHES  := $(patsubst bench/%.c,$(BUILD)/%,$(wildcard bench/*.c)) \
            $(patsubst bench/%.c,$(BUILD)/%_float,$(wildcard bench/*.c))
TESTS    := $(BUILD)/test_photorod $(BUILD)/test_photorod_float $(BUILD)/test_photorod_asan
HDR      := photorod.h
EXHDR    := $(wildcard examples/*.h)

.PHONY: all test check-header bench bench-converge clean
all: $(TESTS) $(EXAMPLES) $(BENCHES)

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/test_photorod: tests/test_photorod.c tests/test_util.h $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -o $@ $< $(LDLIBS)
$(BUILD)/test_photorod_float: tests/test_photorod.c tests/test_util.h $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -DPHOTOROD_REAL=float -o $@ $< $(LDLIBS)
$(BUILD)/test_photorod_asan: tests/test_photorod.c tests/test_util.h $(HDR) | $(BUILD)
	$(CC) $(WARN) -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -o $@ $< $(LDLIBS)

$(BUILD)/%: examples/%.c $(HDR) $(EXHDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) $(OMPFLAGS) -o $@ $< $(LDLIBS)
$(BUILD)/%_float: bench/%.c bench/bench.h $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) $(OMPFLAGS) -DPHOTOROD_REAL=float -o $@ $< $(LDLIBS)
$(BUILD)/%: bench/%.c bench/bench.h $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) $(OMPFLAGS) -o $@ $< $(LDLIBS)

# the header alone, as a user compiles it: C99 (gcc, clang if present), the
# float build with -Wdouble-promotion (no hidden double arithmetic), C++11
check-header: | $(BUILD)
	printf '#define PHOTOROD_IMPLEMENTATION\n#include "../photorod.h"\nint main(void){return 0;}\n' > $(BUILD)/hdr.c
	cp $(BUILD)/hdr.c $(BUILD)/hdr.cpp
	$(CC) $(WARN) -c -o /dev/null $(BUILD)/hdr.c
	$(CC) $(WARN) -Wdouble-promotion -DPHOTOROD_REAL=float -c -o /dev/null $(BUILD)/hdr.c
	$(CC) $(WARN) -DPHOTOROD_STATIC -c -o /dev/null $(BUILD)/hdr.c
	if command -v clang >/dev/null 2>&1; then clang $(WARN) -Wdouble-promotion -DPHOTOROD_REAL=float -c -o /dev/null $(BUILD)/hdr.c; fi
	if command -v g++ >/dev/null 2>&1; then g++ -std=c++11 -Wall -Wextra -Werror -c -o /dev/null $(BUILD)/hdr.cpp; fi
	@echo "header checks passed"

test: check-header $(TESTS)
	./$(BUILD)/test_photorod
	./$(BUILD)/test_photorod_float
	./$(BUILD)/test_photorod_asan

# the benchmarks behind bench/RESULTS.md (about 10 minutes on 2 cores; bench_converge,
# the n x dt frequency table, takes 3 more: make bench-converge)
BENCH_RUN := bench_band bench_band_float bench_step bench_step_float bench_eig bench_eig_float \
             bench_switches bench_switches_float bench_workprec bench_workprec_float
bench: $(BENCHES)
	@for b in $(BENCH_RUN); do echo "== $$b"; ./$(BUILD)/$$b || exit 1; done
bench-converge: $(BUILD)/bench_converge
	./$(BUILD)/bench_converge

clean:
	rm -rf $(BUILD)
