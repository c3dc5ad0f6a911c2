# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
# MESO-LUCIANI: `make demo` and `make test` set up a fresh Debian bookworm machine (as root),
# build, and run.  Both are idempotent: a second run rebuilds only what changed.

# bash with pipefail: a failing build script piped into `tail` must fail the target.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c

BUILD ?= build
JOBS ?= 2
SETUP := cmake/setup-debian.sh
# Written by the set-up step: the LAMMPS source tree whose headers match the installed liblammps.
LAMMPS_SRC_FILE := $(BUILD)/lammps-source-dir

.PHONY: all setup configure build install check-install demo test figures gallery clean format plugin-lammps intree-lammps \
        kokkos-lammps \
        lammps-2024 \
        browser-deps explorer-bench render-demo

all: build

setup:
	@mkdir -p $(BUILD)
	@bash $(SETUP) | tail -n 1 > $(LAMMPS_SRC_FILE).new
	@cmp -s $(LAMMPS_SRC_FILE).new $(LAMMPS_SRC_FILE) || mv $(LAMMPS_SRC_FILE).new $(LAMMPS_SRC_FILE)
	@rm -f $(LAMMPS_SRC_FILE).new

configure: setup
	@test -f $(BUILD)/CMakeCache.txt && grep -q "LAMMPS_SOURCE_DIR:PATH=$$(cat $(LAMMPS_SRC_FILE))$$" $(BUILD)/CMakeCache.txt \
	  || cmake -S . -B $(BUILD) -DLAMMPS_SOURCE_DIR=$$(cat $(LAMMPS_SRC_FILE))

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# lmp-meso on PATH, the plugin, the examples, and the Python package where Debian's
# /usr/bin/python3 finds it (CMakeLists.txt says where each goes).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# The real install, then the README's commands from a temporary folder with no PYTHONPATH
# (CI runs it after `make test`; the test suite checks the same on a temporary prefix).
check-install: install
	unittest/install/from-anywhere.sh $(BUILD) \
	  $$(sed -n 's/^MESO_PYTHON_INSTALL_DIR:STRING=//p' $(BUILD)/CMakeCache.txt) $(PREFIX)

demo: build
	@mkdir -p $(BUILD)/demo
	cd $(BUILD)/demo && $(abspath $(BUILD))/lmp-meso -in $(CURDIR)/examples/demo/in.demo -log log.lammps -screen none
	@grep -B1 'Loop time' $(BUILD)/demo/log.lammps | head -n 1
	@echo "demo: wrote $(BUILD)/demo/pile.png and $(BUILD)/demo/log.lammps"

# A ball of toothpaste dropped in 3d, its surfaces (meso_luciani.surface) and the last one
# rendered by Blender, headless (python/meso_luciani/blender/render.py): about a minute on 2
# cores.  doc/animation.md goes from here to a movie.
RENDER_DEMO := $(BUILD)/render-demo
render-demo: build
	@mkdir -p $(RENDER_DEMO)
	cd $(RENDER_DEMO) && $(abspath $(BUILD))/lmp-meso -in $(CURDIR)/examples/drop-a-blob/in.drop-a-blob \
	  -var scenes $(CURDIR)/examples -var preset toothpaste -var dim 3 -var radius 4 -var time 16 \
	  -var dump_count 4 -log log.lammps -screen none
	PYTHONPATH=python /usr/bin/python3 -m meso_luciani.surface $(RENDER_DEMO)/drop-a-blob.dump \
	  $(RENDER_DEMO)/surfaces
	blender -b --factory-startup --python python/meso_luciani/blender/render.py -- \
	  --mesh '$(RENDER_DEMO)/surfaces/surface.*.obj' --floor $(RENDER_DEMO)/surfaces/floor.obj \
	  --colour 0.5 0.9 0.8 --out $(abspath $(RENDER_DEMO))/blob.png > $(RENDER_DEMO)/blender.log
	@echo "render-demo: wrote $(RENDER_DEMO)/blob.png"

# The figures the docs show; each is made by the code it documents.
figures: build demo render-demo
	PYTHONPATH=python /usr/bin/python3 doc/figures/force_law.py doc/figures/force_law.png
	PYTHONPATH=python /usr/bin/python3 doc/figures/ground_dimple.py doc/figures/ground_dimple.png
	cp $(BUILD)/demo/pile.png doc/figures/demo_pile.png
	cp $(RENDER_DEMO)/blob.png doc/figures/render-demo.png

# Every scene in full, measured: doc/gallery.md and the scenes' pictures (about 10 minutes on 2 cores).
gallery: build
	PYTHONPATH=python /usr/bin/python3 doc/figures/gallery.py

# LAMMPS 29Aug2024, the current stable release, unpacked once into the cache from
# MESO_LAMMPS_TARBALL, ../shared/lammps or the upstream release (MESO_LAMMPS_URL); the plugin and
# in-tree lanes of `make test` build from it.
LAMMPS_2024_FILE := $(BUILD)/lammps-2024-source-dir
lammps-2024:
	@mkdir -p $(BUILD)
	@bash cmake/lammps-29Aug2024.sh | tail -n 1 > $(LAMMPS_2024_FILE)

# The tree the plugin lane builds from: LAMMPS_SOURCE_DIR when given
# (`make plugin-lammps LAMMPS_SOURCE_DIR=/path/to/lammps/src`), else 29Aug2024.
PLUGIN_TREE_SRC = $(if $(LAMMPS_SOURCE_DIR),$(abspath $(LAMMPS_SOURCE_DIR)),$$(cat $(LAMMPS_2024_FILE)))

# A LAMMPS built from that tree with PLUGIN, KOKKOS and OPENMP (PLUGIN_ACCELERATORS=no: without
# the two) and LAMMPS's style testers, cached outside the clone (about 20 minutes the first
# time, with KOKKOS), and the plugin built against it with the README's generic command: the
# tree, the library and the defines, nothing else.
PLUGIN_LAMMPS_FILE := $(BUILD)/plugin-lammps-dir
PLUGIN_ACCELERATORS ?= yes
plugin-lammps: setup lammps-2024
	@MESO_INTREE_ACCELERATORS=$(PLUGIN_ACCELERATORS) LAMMPS_SOURCE_DIR=$(PLUGIN_TREE_SRC) \
	  bash cmake/build-lammps.sh | tail -n 1 > $(PLUGIN_LAMMPS_FILE)
	@cmake -S . -B $(BUILD)/plugin-lammps -DLAMMPS_SOURCE_DIR=$(PLUGIN_TREE_SRC) \
	  -DLAMMPS_LIBRARY=$$(cat $(PLUGIN_LAMMPS_FILE))/liblammps.so \
	  "-DLAMMPS_DEFINES=$$(bash cmake/lammps-defines.sh $$(cat $(PLUGIN_LAMMPS_FILE)))" > /dev/null
	cmake --build $(BUILD)/plugin-lammps -j $(JOBS) --target mesolucianiplugin
	@echo "plugin-lammps: $$(cat $(PLUGIN_LAMMPS_FILE))/lmp takes 'plugin load $(abspath $(BUILD))/plugin-lammps/mesolucianiplugin.so'"

# LAMMPS with this package compiled in, from copies of Debian's 29Sep2021 tree and of
# 29Aug2024 (cached the same way), each with LAMMPS's style testers.  The 29Aug2024 one also
# has KOKKOS (OpenMP and Serial backends) and OPENMP, with this package's /kk and /omp
# variants: `make kokkos-lammps` builds it alone and prints the folder of its lmp last.
# `make test` runs the in-tree lane in that one only (doc/building.md says why).
INTREE_LAMMPS_FILE := $(BUILD)/intree-lammps-dirs
KOKKOS_LAMMPS_FILE := $(BUILD)/kokkos-lammps-dir
KOKKOS_LAMMPS = MESO_INTREE_ACCELERATORS=yes LAMMPS_SOURCE_DIR=$$(cat $(LAMMPS_2024_FILE)) \
  bash cmake/build-lammps-intree.sh | tail -n 1
intree-lammps: setup lammps-2024
	@{ LAMMPS_SOURCE_DIR=$$(cat $(LAMMPS_SRC_FILE)) bash cmake/build-lammps-intree.sh | tail -n 1; \
	   $(KOKKOS_LAMMPS); } > $(INTREE_LAMMPS_FILE)
kokkos-lammps: setup lammps-2024
	@$(KOKKOS_LAMMPS) | tee $(KOKKOS_LAMMPS_FILE)

# playwright-core (npm registry, the version in unittest/browser/package-lock.json) for the
# explorer's browser test; it drives Debian's chromium, which the set-up step installs.
BROWSER_DIR := unittest/browser
browser-deps: $(BROWSER_DIR)/node_modules/.package-lock.json
$(BROWSER_DIR)/node_modules/.package-lock.json: $(BROWSER_DIR)/package-lock.json
	cd $(BROWSER_DIR) && npm ci --no-audit --no-fund --loglevel=error
	@touch $@

# The explorer's measured figures and screenshot: doc/explorer.md (about 1 minute).
explorer-bench: build browser-deps
	node bench/explorer/measure.mjs

test: build plugin-lammps kokkos-lammps browser-deps
	cmake -S . -B $(BUILD) -DMESO_PLUGIN_LAMMPS_DIR=$$(cat $(PLUGIN_LAMMPS_FILE)) \
	  -DMESO_PLUGIN_LAMMPS_SRC=$(PLUGIN_TREE_SRC) \
	  -DMESO_INTREE_LAMMPS_DIRS=$$(cat $(KOKKOS_LAMMPS_FILE)) > /dev/null
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# LAMMPS's own .clang-format settings (test_package_layout.py checks that this changes nothing).
FORMATTED = src/MESO-LUCIANI/*.cpp src/MESO-LUCIANI/*.h src/KOKKOS/*.cpp src/KOKKOS/*.h \
  src/OPENMP/*.cpp src/OPENMP/*.h src/plugin/*.cpp src/plugin/*.h tools/*.cpp unittest/cpp/*.cpp
format:
	clang-format -i $(FORMATTED)

clean:
	rm -rf $(BUILD)
