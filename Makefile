# photorod: header-only library; this builds the examples, tests and benchmarks.
#   make            the examples only (build/whirl, flap, swim, buckle, sweep): make && ./build/whirl
#   make check      quick: the header checks, the C/C++ link test and a quick subset of
#                   the double test runner (test_photorod --quick), well under a minute
#   make test       the whole suite (what .ci/run runs): the header checks, the test
#                   runner in double, float, and double under ASan+UBSan, the sweep
#                   identity check (also through GNU parallel), the C/C++ link test, the
#                   install test, the 32-bit build, the fuzz corpus, the examples' checks
#                   and their ParaView output read back by VTK and ParaView
#   make bench      build and run the benchmarks (prints tables for bench/RESULTS.md);
#                   make bench-build only builds them
#   make web        the teaching page: build/web/index.html (open it from the file; see
#                   examples/web/); make test-web checks it in headless Chromium
#   make figures    the seed's parameter studies (Figs. 3, 4, 7, 8, S3) into examples/figures/
#   make install    photorod.h into $(PREFIX)/include and photorod.pc into
#                   $(PREFIX)/lib/pkgconfig (PREFIX=/usr/local; DESTDIR honoured);
#                   make uninstall removes them
#   make OPENMP=1   build with OpenMP (optional; everything works without it)
CC      ?= cc
CFLAGS  ?= -O2
WARN    := -std=c99 -Wall -Wextra -pedantic -Werror
CXXFLAGS ?= -O2
LDLIBS  := -lm
BUILD   := build
# make install
PREFIX       ?= /usr/local
INCLUDEDIR   ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(PREFIX)/lib/pkgconfig
ifeq ($(OPENMP),1)
  OMPFLAGS := -fopenmp
endif
# does the compiler take -fopenmp? (the sweep tool's OpenMP build, for the
# sweep identity test and make figures; everything else works without it)
HAVE_OMP := $(shell printf 'int main(void){return 0;}' | $(CC) -fopenmp -x c - -o /dev/null 2>/dev/null && echo 1)
ifeq ($(HAVE_OMP),1)
  SWEEP_OMP := $(BUILD)/omp/sweep
  SWEEP_OMP_FLOAT := $(BUILD)/omp/sweep_float
endif

EXAMPLES := $(patsubst examples/%.c,$(BUILD)/%,$(wildcard examples/*.c))
BENCHES  := $(patsubst bench/%.c,$(BUILD)/%,$(wildcard bench/*.c)) \
            $(patsubst bench/%.c,$(BUILD)/%_float,$(wildcard bench/*.c))
TESTS    := $(BUILD)/test_photorod $(BUILD)/test_photorod_float $(BUILD)/test_photorod_asan
HDR      := photorod.h
EXHDR    := $(wildcard examples/*.h)
# for photorod.pc: the version string of photorod.h
VERSION  := $(shell sed -n 's/^.define PHOTOROD_VERSION "\([^"]*\)".*/\1/p' $(HDR))

.PHONY: all check test test-sweep test-parallel test-vtk paraview-frame test-link test-install test-m32 test-mcu web test-web quickstart test-fuzz-corpus fuzz test-examples check-header bench bench-build bench-converge \
        figures install uninstall clean
all: $(EXAMPLES)

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/test_photorod: tests/test_photorod.c tests/test_util.h $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -o $@ $< $(LDLIBS)
$(BUILD)/test_photorod_float: tests/test_photorod.c tests/test_util.h $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -DPHOTOROD_REAL=float -o $@ $< $(LDLIBS)
$(BUILD)/test_photorod_asan: tests/test_photorod.c tests/test_util.h $(HDR) | $(BUILD)
	$(CC) $(WARN) -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -o $@ $< $(LDLIBS)

$(BUILD)/omp/%: examples/%.c $(HDR) $(EXHDR) | $(BUILD)
	mkdir -p $(BUILD)/omp
	$(CC) $(WARN) $(CFLAGS) -fopenmp -o $@ $< $(LDLIBS)
$(BUILD)/sweep_float: examples/sweep.c $(HDR) $(EXHDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -DPHOTOROD_REAL=float -o $@ $< $(LDLIBS)
$(BUILD)/omp/sweep_float: examples/sweep.c $(HDR) $(EXHDR) | $(BUILD)
	mkdir -p $(BUILD)/omp
	$(CC) $(WARN) $(CFLAGS) -fopenmp -DPHOTOROD_REAL=float -o $@ $< $(LDLIBS)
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

test: check-header $(TESTS) bench-build test-sweep test-parallel test-link test-install quickstart test-m32 test-mcu test-web \
      test-fuzz-corpus test-examples test-vtk
	./$(BUILD)/test_photorod
	./$(BUILD)/test_photorod_float
	./$(BUILD)/test_photorod_asan

# the quick subset (tu_quick in tests/test_photorod.c), double only
check: check-header test-link quickstart $(BUILD)/test_photorod
	./$(BUILD)/test_photorod --quick

# the QUICK START of photorod.h's top comment, cut out, compiled and run as a user would
quickstart: | $(BUILD)
	sed -n '/^ \* QUICK START/,/^ \*     }$$/p' $(HDR) | sed -n '3,$$p' | sed 's/^ \*     //' > $(BUILD)/quickstart.c
	$(CC) $(WARN) $(CFLAGS) -I. -o $(BUILD)/quickstart $(BUILD)/quickstart.c $(LDLIBS)
	./$(BUILD)/quickstart

# The fuzz harness (tests/fuzz_scene.c) under ASan+UBSan: make test replays
# the committed corpus (tests/fuzz_corpus/, every known reproducer included);
# make fuzz runs libFuzzer (clang) on a copy of it for FUZZ_SECONDS per
# precision, both at once, or the harness's own random driver without clang's
# libFuzzer. Findings land in build/fuzz_findings_*/. The time bound per input
# is 60 s of wall time: one pr_step may spend its whole Newton budget (5000
# iterations, about 2.5 s under ASan and libFuzzer's instrumentation at n = 32),
# and the machine may be shared.
FUZZ_SAN     := -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_SECONDS ?= 1800
HAVE_LIBFUZZER := $(shell printf 'int LLVMFuzzerTestOneInput(const unsigned char*d, unsigned long n){(void)d;(void)n;return 0;}' \
                  | clang -fsanitize=fuzzer -x c - -o /dev/null 2>/dev/null && echo 1)
$(BUILD)/fuzz_scene: tests/fuzz_scene.c $(HDR) | $(BUILD)
	$(CC) $(WARN) $(FUZZ_SAN) -o $@ $< $(LDLIBS)
$(BUILD)/fuzz_scene_float: tests/fuzz_scene.c $(HDR) | $(BUILD)
	$(CC) $(WARN) $(FUZZ_SAN) -DPHOTOROD_REAL=float -o $@ $< $(LDLIBS)
test-fuzz-corpus: $(BUILD)/fuzz_scene $(BUILD)/fuzz_scene_float
	sh tests/fuzz_replay.sh $(BUILD)
$(BUILD)/fuzz_scene_lf: tests/fuzz_scene.c $(HDR) | $(BUILD)
	clang $(WARN) -O1 -g -DFUZZ_LIBFUZZER -fsanitize=fuzzer,address,undefined -o $@ $< $(LDLIBS)
$(BUILD)/fuzz_scene_lf_float: tests/fuzz_scene.c $(HDR) | $(BUILD)
	clang $(WARN) -O1 -g -DFUZZ_LIBFUZZER -DPHOTOROD_REAL=float -fsanitize=fuzzer,address,undefined -o $@ $< $(LDLIBS)
ifeq ($(HAVE_LIBFUZZER),1)
fuzz: $(BUILD)/fuzz_scene $(BUILD)/fuzz_scene_lf $(BUILD)/fuzz_scene_lf_float
	./$(BUILD)/fuzz_scene --dict > $(BUILD)/fuzz_scene.dict
	for p in double float; do rm -rf $(BUILD)/fuzz_corpus_$$p; mkdir -p $(BUILD)/fuzz_corpus_$$p $(BUILD)/fuzz_findings_$$p; \
	  cp tests/fuzz_corpus/*.txt $(BUILD)/fuzz_corpus_$$p/; done
	(./$(BUILD)/fuzz_scene_lf -timeout=60 -max_total_time=$(FUZZ_SECONDS) -dict=$(BUILD)/fuzz_scene.dict \
	   -artifact_prefix=$(BUILD)/fuzz_findings_double/ $(BUILD)/fuzz_corpus_double > $(BUILD)/fuzz_double.log 2>&1; \
	   echo "double: exit $$?" >> $(BUILD)/fuzz_double.log) & \
	(./$(BUILD)/fuzz_scene_lf_float -timeout=60 -max_total_time=$(FUZZ_SECONDS) -dict=$(BUILD)/fuzz_scene.dict \
	   -artifact_prefix=$(BUILD)/fuzz_findings_float/ $(BUILD)/fuzz_corpus_float > $(BUILD)/fuzz_float.log 2>&1; \
	   echo "float: exit $$?" >> $(BUILD)/fuzz_float.log) & \
	wait
	tail -n 3 $(BUILD)/fuzz_double.log $(BUILD)/fuzz_float.log
	@if ls $(BUILD)/fuzz_findings_*/crash-* $(BUILD)/fuzz_findings_*/timeout-* $(BUILD)/fuzz_findings_*/leak-* \
	     $(BUILD)/fuzz_findings_*/oom-* >/dev/null 2>&1; then echo "fuzz: findings in $(BUILD)/fuzz_findings_*"; exit 1; fi
	@echo "fuzz: no findings (slow-unit-* files, if any, are inputs over 10 s, within the 60 s bound)"
else
fuzz: $(BUILD)/fuzz_scene $(BUILD)/fuzz_scene_float
	mkdir -p $(BUILD)/fuzz_findings_double $(BUILD)/fuzz_findings_float
	./$(BUILD)/fuzz_scene --random 1000000000 --seed 1 --seconds $(FUZZ_SECONDS) --save $(BUILD)/fuzz_findings_double & \
	./$(BUILD)/fuzz_scene_float --random 1000000000 --seed 2 --seconds $(FUZZ_SECONDS) --save $(BUILD)/fuzz_findings_float & \
	wait
endif

# the examples with hostile arguments and unwritable outputs
test-examples: $(EXAMPLES)
	sh tests/test_examples.sh $(BUILD)

# the examples' ParaView time series (--vtk DIR) read back by VTK's reader and by ParaView's PVD
# reader, against the CSVs of the same run (the script installs Debian's python3-vtk9 and
# python3-paraview if missing)
test-vtk: $(EXAMPLES)
	sh tests/test_vtk.sh $(BUILD)

# one frame of a whirl run's time series rendered by ParaView (pvbatch, under xvfb-run: Debian's
# ParaView renders through X) into $(BUILD)/whirl_paraview.png: the gallery's picture
paraview-frame: $(BUILD)/whirl
	rm -rf $(BUILD)/paraview && ./$(BUILD)/whirl --out $(BUILD)/paraview --vtk $(BUILD)/paraview/vtk > /dev/null
	xvfb-run -a pvbatch examples/paraview_frame.py $(BUILD)/paraview/vtk/series.pvd $(BUILD)/whirl_paraview.png

# the size and range tests on a 32-bit build (gcc -m32, natively or under
# qemu-i386; the script installs Debian's gcc-multilib and qemu-user if missing)
test-m32: | $(BUILD)
	sh tests/test_m32.sh $(BUILD)

# The teaching page (examples/web/): the glue compiled to WebAssembly by clang and wasm-ld, no
# C library (examples/web/libc/ has the two headers photorod.h includes), in double and float;
# both embedded as base64 in photorod_wasm.js so that index.html works opened from a file.
WEB      := $(BUILD)/web
WASM_CC  ?= clang
WASM_LD  ?= $(shell command -v wasm-ld 2>/dev/null || command -v wasm-ld-14 2>/dev/null || echo wasm-ld)
WASM_FLAGS := --target=wasm32 -mbulk-memory -O2 $(WARN) -Wdouble-promotion -isystem examples/web/libc
WEB_SRC  := examples/web/photorod_web.c $(wildcard examples/web/libc/*.h) $(HDR)
$(WEB):
	mkdir -p $(WEB)
$(WEB)/photorod_double.wasm: $(WEB_SRC) | $(WEB)
	$(WASM_CC) $(WASM_FLAGS) -c -o $(WEB)/photorod_double.o examples/web/photorod_web.c
	$(WASM_LD) --no-entry --strip-all -o $@ $(WEB)/photorod_double.o
$(WEB)/photorod_float.wasm: $(WEB_SRC) | $(WEB)
	$(WASM_CC) $(WASM_FLAGS) -DPHOTOROD_REAL=float -c -o $(WEB)/photorod_float.o examples/web/photorod_web.c
	$(WASM_LD) --no-entry --strip-all -o $@ $(WEB)/photorod_float.o
$(WEB)/photorod_wasm.js: $(WEB)/photorod_double.wasm $(WEB)/photorod_float.wasm
	{ printf '/* made by make web: photorod.h + examples/web/photorod_web.c as WebAssembly, base64 */\n'; \
	  printf 'var PHOTOROD_WASM = {\n  double: "'; base64 -w0 $(WEB)/photorod_double.wasm; \
	  printf '",\n  float: "'; base64 -w0 $(WEB)/photorod_float.wasm; printf '"\n};\n'; } > $@.tmp
	mv $@.tmp $@
$(WEB)/index.html: examples/web/index.html | $(WEB)
	cp $< $@
web: $(WEB)/index.html $(WEB)/photorod_wasm.js

# the page in headless Chromium against the same glue built natively (tests/web_host.c): the
# midpoint after a fixed run to 1e-9, speeds, a screenshot in build/web/; the script installs
# Debian's chromium (and clang, lld) when missing, or says why it skips
test-web:
	MAKE="$(MAKE)" CC="$(CC)" sh tests/test_web.sh $(BUILD)

# the Cortex-M4F build (examples/mcu/, issue 16): the Fig. 2 scene in float under
# qemu-system-arm -M mps2-an386 -icount, against the host float build; no double
# symbols in the image, the step path's stack at most 2 KiB; prints sizes, stack
# and instructions per step (the script installs Debian's gcc-arm-none-eabi,
# libnewlib-arm-none-eabi and qemu-system-arm if missing)
test-mcu: | $(BUILD)
	sh tests/test_mcu.sh $(BUILD)

# the implementation compiled as C, linked into a C++ program that only
# includes the header (the extern "C" block); skipped without a C++ compiler
$(BUILD)/link_impl.o: tests/link_impl.c $(HDR) | $(BUILD)
	$(CC) $(WARN) $(CFLAGS) -c -o $@ $<
test-link: $(BUILD)/link_impl.o
	@if command -v $(CXX) >/dev/null 2>&1; then \
	  echo "$(CXX) -std=c++11 -Wall -Wextra -pedantic -Werror $(CXXFLAGS) -c -o $(BUILD)/link_user.o tests/link_user.cpp"; \
	  $(CXX) -std=c++11 -Wall -Wextra -pedantic -Werror $(CXXFLAGS) -c -o $(BUILD)/link_user.o tests/link_user.cpp && \
	  echo "$(CXX) -o $(BUILD)/link_test $(BUILD)/link_impl.o $(BUILD)/link_user.o $(LDLIBS)" && \
	  $(CXX) -o $(BUILD)/link_test $(BUILD)/link_impl.o $(BUILD)/link_user.o $(LDLIBS) && \
	  ./$(BUILD)/link_test; \
	else echo "skip test-link: no C++ compiler ($(CXX))"; fi

# make install / uninstall into scratch directories (pkg-config build skipped without pkg-config)
test-install:
	MAKE="$(MAKE)" CC="$(CC)" sh tests/test_install.sh

# a sweep as shards through GNU parallel = the serial CSV, byte for byte (the script installs
# Debian's parallel if missing)
test-parallel: $(BUILD)/sweep
	sh tests/test_parallel.sh ./$(BUILD)/sweep

# the sweep tool: serial = OpenMP = concatenated shards, byte for byte, in double and float
test-sweep: $(BUILD)/sweep $(SWEEP_OMP) $(BUILD)/sweep_float $(SWEEP_OMP_FLOAT)
	sh tests/test_sweep.sh ./$(BUILD)/sweep $(SWEEP_OMP)
	sh tests/test_sweep.sh ./$(BUILD)/sweep_float $(SWEEP_OMP_FLOAT)

# the benchmarks behind bench/RESULTS.md (about 8 minutes on 2 cores; bench_converge,
# the n x dt frequency table, takes 3 more: make bench-converge; bench_adaptive's
# comparison with the converged reference one more: build/bench_adaptive converged)
BENCH_RUN := bench_band bench_band_float bench_step bench_step_float bench_eig bench_eig_float \
             bench_switches bench_switches_float bench_workprec bench_workprec_float bench_flow bench_flow_float \
             bench_free bench_free_float \
             bench_dyn bench_dyn_float bench_onset bench_stiff bench_orbit \
             bench_adaptive
ifeq ($(HAVE_OMP),1)
  BENCH_FLOW_OMP := $(BUILD)/omp/bench_flow
endif
$(BUILD)/omp/bench_flow: bench/bench_flow.c bench/bench.h $(HDR) | $(BUILD)
	mkdir -p $(BUILD)/omp
	$(CC) $(WARN) $(CFLAGS) -fopenmp -o $@ $< $(LDLIBS)
bench-build: $(BENCHES) $(SWEEP_OMP) $(BENCH_FLOW_OMP)
bench: bench-build
	@for b in $(BENCH_RUN); do echo "== $$b"; ./$(BUILD)/$$b || exit 1; done
	@if [ -n "$(BENCH_FLOW_OMP)" ]; then echo "== bench_flow with OpenMP"; ./$(BENCH_FLOW_OMP) || exit 1; fi
	@echo "== bench_sweep (OpenMP speed-up of the sweep tool)"
	@if [ -n "$(SWEEP_OMP)" ]; then sh bench/bench_sweep.sh ./$(SWEEP_OMP); else echo "skipped: no OpenMP"; fi
bench-converge: $(BUILD)/bench_converge
	./$(BUILD)/bench_converge

# The seed's parameter studies as CSV + SVG in examples/figures/ (about 4 minutes
# on 2 cores with OpenMP; see examples/figures/README.md for what each shows).
# Each sweep row is one run of the scene from the pre-stress, n 32, dt 1 ms.
FIG   := examples/figures
SWEEP := $(or $(SWEEP_OMP),$(BUILD)/sweep)
figures: $(SWEEP) $(BUILD)/whirl
	mkdir -p $(FIG)
	@echo "== Fig. 3A, 7A, 7D: intensity (Lb 0.95, phi 120, psi1 30, psi2 0)"
	$(SWEEP) --sweep intensity=25:500:20 --t_end 20 --out $(FIG)/fig3a_intensity.csv \
	  --plot frequency_hz,mean_Fx_N,mean_Fx_N~frequency_hz,radius_swing \
	  --svg $(FIG)/fig3a_frequency.svg,$(FIG)/fig7a_thrust.svg,$(FIG)/fig7d_thrust_vs_frequency.svg,$(FIG)/fig3a_swing.svg \
	  --title "Fig. 3A|Fig. 7A|Fig. 7D|Fig. 3A (shape)"
	@echo "== Fig. 3B, 7B: light direction psi1 for psi2 0, 45, 90 (Lb 0.95, phi 120, 200 W/m^2)"
	$(SWEEP) --sweep psi1=0:180:19 --sweep psi2=0,45,90 --t_end 10 --out $(FIG)/fig3b_direction.csv \
	  --plot frequency_hz,mean_Fx_N --svg $(FIG)/fig3b_frequency.svg,$(FIG)/fig7b_thrust.svg \
	  --title "Fig. 3B|Fig. 7B"
	@echo "== Fig. S3: psi1 in 5 degree steps, psi2 0: symmetry about psi1 = 90"
	$(SWEEP) --sweep psi1=0:180:37 --t_end 10 --out $(FIG)/figS3_symmetry.csv \
	  --plot frequency_hz,mean_Fx_N,whirl_turns --svg $(FIG)/figS3_frequency.svg,$(FIG)/figS3_thrust.svg,$(FIG)/figS3_turns.svg \
	  --title "Fig. S3A|Fig. S3B|Fig. S3 (sense)"
	@echo "== Fig. 4A, 7C: twist phi for the four Lb (500 W/m^2, psi1 30, psi2 0)"
	$(SWEEP) --intensity 500 --sweep phi=0,15,30,45,60,120,180 --sweep Lb=0.9,0.925,0.95,0.975 --out $(FIG)/fig4_twist.csv \
	  --plot frequency_hz,mean_Fx_N --svg $(FIG)/fig4a_frequency.svg,$(FIG)/fig7c_thrust.svg --title "Fig. 4A|Fig. 7C"
	@echo "== Fig. 8: square 15 x 15 um and rectangle 15 wide x 22 um thick (Lb 0.95, phi 120, 500 W/m^2, light along X)"
	mkdir -p $(FIG)/fig8_square $(FIG)/fig8_rect
	./$(BUILD)/whirl --Lb 0.95 --phi 120 --intensity 500 --psi1 0 --psi2 0 --section square --width 15e-6 \
	  --thickness 15e-6 --t_end 6 --out $(FIG)/fig8_square > $(FIG)/fig8_square/summary.tmp
	grep -v '^wall_s=' $(FIG)/fig8_square/summary.tmp > $(FIG)/fig8_square/summary.txt; rm -f $(FIG)/fig8_square/summary.tmp
	./$(BUILD)/whirl --Lb 0.95 --phi 120 --intensity 500 --psi1 0 --psi2 0 --section rect --width 15e-6 \
	  --thickness 22e-6 --t_end 6 --out $(FIG)/fig8_rect > $(FIG)/fig8_rect/summary.tmp
	grep -v '^wall_s=' $(FIG)/fig8_rect/summary.tmp > $(FIG)/fig8_rect/summary.txt; rm -f $(FIG)/fig8_rect/summary.tmp
	@echo "figures written to $(FIG)/"

# header-only: the header, and a pkg-config file for its -I (and -lm)
install:
	mkdir -p $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(PKGCONFIGDIR)
	cp $(HDR) $(DESTDIR)$(INCLUDEDIR)/photorod.h
	chmod 644 $(DESTDIR)$(INCLUDEDIR)/photorod.h
	printf '%s\n' 'prefix=$(PREFIX)' 'includedir=$(patsubst $(PREFIX)/%,$${prefix}/%,$(INCLUDEDIR))' '' \
	  'Name: photorod' 'Description: header-only C library for light-driven elastic fibers' \
	  'Version: $(VERSION)' 'Cflags: -I$${includedir}' 'Libs: -lm' > $(DESTDIR)$(PKGCONFIGDIR)/photorod.pc
	chmod 644 $(DESTDIR)$(PKGCONFIGDIR)/photorod.pc
uninstall:
	rm -f $(DESTDIR)$(INCLUDEDIR)/photorod.h $(DESTDIR)$(PKGCONFIGDIR)/photorod.pc

clean:
	rm -rf $(BUILD)
