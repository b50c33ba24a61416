# phong — the two commands: `make demo` and `make test`. Both install the Debian packages they need (only
# those missing), configure and build in Release; CI (.ci/run) calls `make test`.

BUILD    ?= build
JOBS     ?= $(shell nproc)
DEB_PKGS := cmake g++ make pkg-config libglm-dev nlohmann-json3-dev libcli11-dev libassimp-dev libstb-dev \
            libgtest-dev assimp-testmodels libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps build demo test clean bench

all: build

# Installs only the packages that are missing (dpkg-query says which), so a machine that has them all
# never touches apt.
deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/phong demo -o out/demo.png

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) out

# phong against Mesa llvmpipe, side by side (bench/); the JSON goes to out/bench.json.
bench: build
	@mkdir -p out
	$(BUILD)/bench/phong_bench --frames 15 --scaling --json out/bench.json
