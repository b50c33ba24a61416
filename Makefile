# phong — the two commands: `make demo` and `make test`. Both install the Debian packages they need (only
# those missing), configure and build in Release; CI (.ci/run) calls `make test`.

BUILD    ?= build
JOBS     ?= $(shell nproc)
# munge slurmctld slurmd slurm-client: the one-node Slurm cluster tests/batch/slurm_cluster_test.sh starts and
# stops itself (issue 20). Their system services stay off: Debian starts slurmctld and slurmd only once an
# /etc/slurm/slurm.conf exists, and the system munged (if systemd starts one) is not the test's.
DEB_PKGS := cmake g++ make pkg-config libglm-dev nlohmann-json3-dev libcli11-dev libassimp-dev libstb-dev \
            libgtest-dev libjpeg62-turbo-dev libpng-dev libssl-dev libdeflate-dev assimp-testmodels libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri \
            clang-14 libclang-rt-14-dev lld libsdl2-dev libimgui-dev xvfb ccache qemu-user \
            python3-dev pybind11-dev python3-numpy python3-pil python3-pytest python3-setuptools python3-pip \
            munge slurmctld slurmd slurm-client

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
# ccache (a Debian package make deps installs) makes rebuilds after a one-file change or a fresh clone cheap.
# Looked up when a build is configured, not when make starts: on a fresh machine `make deps` installs ccache
# in the same run.
LAUNCHER = $$(command -v ccache >/dev/null 2>&1 && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# Paths relative to the clone, and the build directory out of the hash of debug builds (the sanitizer and fuzz
# builds are -g): a second clone anywhere on the machine then hits the first one's objects. (Their debug info
# then names the first clone's build directory as the compilation directory; sources are found relatively.)
export CCACHE_BASEDIR   := $(CURDIR)
export CCACHE_NOHASHDIR := 1

.PHONY: all deps build demo course check test install test-aarch64 clean bench bench-models bench-batch fuzz fuzz-build test-fuzz test-asan test-tsan \
        web serve bench-web

all: build

# Installs only the packages of $(1) that are missing (dpkg-query says which), so a machine that has them
# all never touches apt.
define install-missing
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
endef

deps:
	$(call install-missing,$(DEB_PKGS))

# The Python module asked for, not only built where pybind11 is found: without its packages the configure
# fails with the reason, instead of the suite passing without its Python tests.
$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPHONG_BUILD_PYTHON=ON $(LAUNCHER)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/phong demo -o out/demo.png

# The course images (scenes/course/README.md): every term alone, attenuation, shininess, Phong vs Blinn,
# flat/Gouraud/Phong, N_X normalised or not, screen vs perspective interpolation.
course: build
	scenes/course/render.sh $(BUILD)/phong out/course

# The quick loop, after each change: the Release build and its ctest suite without what builds or starts
# another world — the library installed and built into other projects (install), the page compiled to
# WebAssembly and driven in Chromium (web), the Slurm cluster (cluster) — and the sweeps that repeat other
# tests' checks over a wider matrix (sweep: every SIMD target and thread count, the emulated processors, every
# bad input through the CLI, the bench's smoke run); no sanitizers. `make test` runs all.
CHECK_EXCLUDE := install|web|cluster|sweep
check: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -LE '$(CHECK_EXCLUDE)'

# The library (static and shared), its headers, CMake package and phong.pc, and the programs, under PREFIX
# (docs/library.md): make install PREFIX=$HOME/.local
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# The whole suite, then (issue 7) a short fuzz pass, the unit suite again under ASan + UBSan, and the render
# tests (both rasterizers, the tiled one threaded) under TSan, each in its own build directory.
test: build web
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	$(MAKE) --no-print-directory test-fuzz test-asan test-tsan

# ---- fuzzing and sanitizers (issue 7; tests/fuzz/README.md) ----------------------------------------------
FUZZ_BUILD   ?= build-fuzz
TSAN_BUILD   ?= build-tsan
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := fuzz_scene fuzz_obj fuzz_ply fuzz_stl fuzz_render fuzz_texture
# The unit suite's render tests: whole frames through both rasterizers, the tiled one on several threads, with
# its geometry pass, and batch runs (tests/CMakeLists.txt compiles only their files in the TSan build).
TSAN_TESTS   := ThreadPool*:Tiled*:RenderReference*:PipelineRender*:Shading*:Scanline*:GeometryOutputs.EqualRenderAovsBitForBit:GeometryOutputs.Multisampled*:BatchRun.*

# One instrumented build (clang, -fsanitize=fuzzer-no-link,address,undefined) for both the fuzz targets and
# the unit suite under ASan + UBSan: the library compiled once for both, not twice.
$(FUZZ_BUILD)/CMakeCache.txt: | deps
	CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPHONG_FUZZ=ON \
	  -DPHONG_NATIVE=ON $(LAUNCHER)

fuzz-build: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)

# Each target for FUZZ_SECONDS (one at a time), from the committed seeds plus what earlier runs found.
fuzz: fuzz-build
	tests/fuzz/run.sh $(FUZZ_BUILD) seconds $(FUZZ_SECONDS)

test-fuzz: fuzz-build
	FUZZ_JOBS=$(JOBS) tests/fuzz/run.sh $(FUZZ_BUILD) ci 50000

# The sanitizer builds compile one SIMD target, this machine's (PHONG_NATIVE): the kernels' code is the same
# source for every target, and the dispatch itself is tested by the main build's suite.
# No suppressions. detect_leaks: the library must not leak either. The unit suite runs as two shards, one
# per core, beside the kernels.
ASAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1
test-asan: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target phong phong_tests phong_kernel_tests_native
	$(ASAN_ENV) $(FUZZ_BUILD)/tests/kernels/phong_kernel_tests_native --gtest_brief=1
	tests/run_shards.sh 2 env $(ASAN_ENV) $(FUZZ_BUILD)/tests/phong_tests --gtest_brief=1

$(TSAN_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPHONG_SANITIZE=thread -DPHONG_NATIVE=ON \
	  $(LAUNCHER)

# No suppressions. halt_on_error: the first data race fails the stage.
test-tsan: deps $(TSAN_BUILD)/CMakeCache.txt
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target phong phong_tests
	TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 $(TSAN_BUILD)/tests/phong_tests --gtest_brief=1 \
	  --gtest_filter='$(TSAN_TESTS)'

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(TSAN_BUILD) out

# phong against Mesa llvmpipe, side by side (bench/); the JSON goes to out/bench.json.
bench: build
	@mkdir -p out
	$(BUILD)/bench/phong_bench --frames 15 --scaling --json out/bench.json
	$(BUILD)/bench/phong_bench --matrix --frames 7 --json out/bench-matrix.json

# Each lighting model (phong/lighting_models.h) against llvmpipe running the same formula in the oracle's
# specialised GLSL: the 8-light plane per model and the 100k torus with Cook–Torrance (bench/scenes/models/;
# apart from `make bench` to keep its run time). JSON to out/bench-models.json.
bench-models: build
	@mkdir -p out
	$(BUILD)/bench/phong_bench --frames 15 --json out/bench-models.json bench/scenes/models/*.json

# phong batch's views/s against llvmpipe rendering the same views (docs/batch.md); needs ../shared/data.
bench-batch: build
	$(BUILD)/bench/phong_batch_bench

# ---- the aarch64 cross build (issue 15; cmake/toolchains/aarch64-linux-gnu.cmake) -------------------------
# Debian's cross compiler and the arm64 libraries of its multiarch; the unit suite and the kernels of both
# aarch64 targets (neon, scalar) run under qemu-aarch64. Not part of `make test` (a second full build, and the
# suite runs ~10x slower emulated): run it after changing the fast path or the build.
ARM_BUILD ?= build-aarch64
ARM_PKGS  := g++-aarch64-linux-gnu qemu-user libassimp-dev:arm64 libgtest-dev:arm64 libstb-dev:arm64 \
             libjpeg62-turbo-dev:arm64 libpng-dev:arm64 libssl-dev:arm64 libdeflate-dev:arm64 zlib1g-dev:arm64 \
             libegl-dev:arm64 libopengl-dev:arm64 libgl-dev:arm64
# No -L /usr/aarch64-linux-gnu: that sysroot's dynamic loader is the cross toolchain's glibc, older than the
# arm64 libc6 the libraries above bring, and the two mixed hang in pthread_create. The multiarch files
# (/lib/ld-linux-aarch64.so.1, /usr/lib/aarch64-linux-gnu) are one glibc.
ARM_QEMU  := qemu-aarch64

deps-aarch64: deps
	@dpkg --print-foreign-architectures | grep -qx arm64 || { $(SUDO) dpkg --add-architecture arm64 && $(SUDO) apt-get update -qq; }
	$(call install-missing,$(ARM_PKGS))

$(ARM_BUILD)/CMakeCache.txt: | deps-aarch64
	cmake -S . -B $(ARM_BUILD) -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake \
	  -DCMAKE_BUILD_TYPE=Release $(LAUNCHER)

test-aarch64: deps-aarch64 $(ARM_BUILD)/CMakeCache.txt
	cmake --build $(ARM_BUILD) -j $(JOBS) --target phong phong_tests phong_kernel_tests_neon phong_kernel_tests_scalar
	$(ARM_QEMU) $(ARM_BUILD)/phong --version
	ctest --test-dir $(ARM_BUILD) -L kernels --output-on-failure
	tests/run_shards.sh 2 $(ARM_QEMU) $(ARM_BUILD)/tests/phong_tests --gtest_brief=1

# ---- the web page (issue 21; docs/web.md) ----------------------------------------------------------------
# The library compiled to WebAssembly by Debian's Emscripten 3.1.6 (cmake/toolchains/emscripten.cmake: one
# SIMD target per module, one thread, no Assimp/libpng/libjpeg/OpenSSL), with web/'s page, in $(WEB_SITE): any
# static file server serves it. The suite's web.page test (tests/web/page_test.py) drives Debian's Chromium
# through chromedriver and Selenium, which is why `make check` and `make test` build it first.
WEB_PKGS  := emscripten chromium chromium-driver python3-selenium python3-pil
DEB_PKGS  += $(WEB_PKGS)
# Two modules, one per SIMD target (a browser without SIMD128 cannot compile a module that has it): the
# simd128 one in $(WEB_BUILD), the scalar one in $(WEB_SCALAR_BUILD); the page loads the one the browser runs.
WEB_BUILD        ?= $(BUILD)/web-build
WEB_SCALAR_BUILD ?= $(BUILD)/web-build-scalar
WEB_SITE         ?= $(BUILD)/web
PORT             ?= 8021
WEB_CONFIGURE     = cmake -S . -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/emscripten.cmake -DCMAKE_BUILD_TYPE=Release \
                    -DPHONG_WEB_OUTPUT=$(abspath $(WEB_SITE)) $(LAUNCHER) -Wno-dev

$(WEB_BUILD)/CMakeCache.txt: | deps
	$(WEB_CONFIGURE) -B $(WEB_BUILD) -DPHONG_SIMD_TARGETS=simd128

$(WEB_SCALAR_BUILD)/CMakeCache.txt: | deps
	$(WEB_CONFIGURE) -B $(WEB_SCALAR_BUILD) -DPHONG_SIMD_TARGETS=scalar

web: deps $(WEB_BUILD)/CMakeCache.txt $(WEB_SCALAR_BUILD)/CMakeCache.txt
	cmake --build $(WEB_BUILD) -j $(JOBS) --target phong_web_site
	cmake --build $(WEB_SCALAR_BUILD) -j $(JOBS) --target phong_web_site

# The page on http://127.0.0.1:$(PORT)/ (PORT=... for another), until interrupted.
serve: web
	@echo "phong: http://127.0.0.1:$(PORT)/"
	python3 -m http.server --bind 127.0.0.1 --directory $(WEB_SITE) $(PORT)

# Frames per second of the page while a slider moves, in headless Chromium (docs/web.md, "Speed").
bench-web: build web
	/usr/bin/python3 bench/web_frame_rate.py $(WEB_SITE)
