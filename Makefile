# drl_nav: `make demo` and `make test` work on a fresh Debian 12 machine:
# each installs what is missing (apt), builds the catkin workspace, and runs.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
# The pyenv python3 on PATH cannot see ROS; Debian's can.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_HOSTNAME := localhost
export OPENBLAS_NUM_THREADS := 1
export PYTHONDONTWRITEBYTECODE := 1

WS := catkin_ws
SETUP := source $(WS)/devel/setup.bash
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
JOBS ?= 2
# The run names of a grid's three seeds of each combination given: $(call seeds,sac_dense td3_dense).
seeds = $(foreach c,$(1),$(c)_s0 $(c)_s1 $(c)_s2)

APT_PACKAGES := \
  cmake g++ make pkg-config catkin python3-catkin-pkg ros-core-dev rosbash \
  libtf2-ros-dev python3-tf2-ros libtf2-geometry-msgs-dev liburdf-dev ros-robot-state-publisher \
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-std-srvs \
  python3-rospy python3-rostest python3-rosbag python3-roslaunch python3-rostopic python3-rosservice \
  libode-dev libsdformat-dev libassimp-dev libyaml-cpp-dev libgtest-dev liboctomap-dev octomap-tools \
  python3-numpy python3-scipy python3-yaml python3-pytest python3-matplotlib python3-torch \
  rviz xvfb xauth imagemagick libgl1-mesa-dri python3-visualization-msgs libvisualization-msgs-dev \
  python3-actionlib python3-move-base-msgs python3-venv

# The grid runs on Ray, which only PyPI has: a venv beside Debian's packages (numpy pinned to Debian's, which
# Ray's wheel would otherwise replace). rosrun drl_nav experiments starts itself in it.
VENV := .venv
RAY_VERSION := 2.61.0

.PHONY: all deps venv build test demo demo-sim bench results retrain retrain-initial-zero retrain-thesis-method \
  retrain-dynamic retrain-randomised retrain-cloud retrain-memory retrain-memory-structures retrain-memory-gamma pilot-memory pilot-structures pilot-structures-220k pilot-partitions pilot-gamma pilot-long estimate-cluttered evaluate-corridors status carry queue clean

all: build

deps:
	@missing=$$(for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make: installing from Debian:" $$missing; \
	  $(SUDO) apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

venv: $(VENV)/ray-$(RAY_VERSION).installed
$(VENV)/ray-$(RAY_VERSION).installed: | deps
	/usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(VENV)/bin/pip install -q --disable-pip-version-check "ray==$(RAY_VERSION)" \
	  "numpy==$$(/usr/bin/python3 -c 'import numpy; print(numpy.__version__)')"
	touch $@

build: deps
	cd $(WS) && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release -j$(JOBS)

# gtest (core), rostest (wiring), pytest (tools). catkin_make run_tests exits 0
# even when a test fails: catkin_test_results gives the verdict.
test: build venv
	rm -rf $(WS)/build/test_results
	cd $(WS) && catkin_make run_tests -j$(JOBS)
	cd $(WS) && catkin_test_results build/test_results
	$(SETUP) && /usr/bin/python3 -m pytest -q tests/python

# The shipped SAC-dense policy on the sparse world's 64 episodes: bag, table, figures in out/demo; then among
# moving obstacles, the same episodes with 8 movers (sparse_dynamic), in out/demo_dynamic.
demo: build
	$(SETUP) && rosrun drl_nav demo --out $(CURDIR)/out/demo
	$(SETUP) && rosrun drl_nav demo --world sparse_dynamic --out $(CURDIR)/out/demo_dynamic

# The simulator and the mapper alone, on a scripted drive.
demo-sim: build
	$(SETUP) && rosrun drl_nav demo_drive

bench: build
	$(SETUP) && rosrun drl_nav bench

# The reports and their figures from the committed runs (no training), each from its grid's recipe in
# config/grids/: each grid in GRIDS reported from its published runs in results/grids/<grid>/ to its recipe's
# report/out (docs/results.md for the shipped grid, beside the thesis-method grid and the first guided grid).
GRIDS := rest thesis_method initial_zero dynamic randomised memory cloud memory_gamma
results: build
	for grid in $(GRIDS); do $(SETUP) && rosrun drl_nav experiments report --grid $(CURDIR)/config/grids/$$grid.yaml; done

# Each grid from scratch, by its recipe (config/grids/<grid>.yaml says what and how long), resumable: run it again
# after an interruption. Each finished run is validated, evaluated and copied into results/grids/<grid>/; then the
# grid's report is written.
retrain: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/rest.yaml
retrain-initial-zero: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/initial_zero.yaml
retrain-thesis-method: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/thesis_method.yaml
# Among moving obstacles: five combinations x 3 seeds trained in train_dynamic, tested on sparse_dynamic and crowd
# (and on the static worlds) beside A*+DWA.
retrain-dynamic: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/dynamic.yaml
# The state from the 3D cloud: SAC, TD3 and DDPG dense x 3 seeds in train_low, A*+DWA on the cloud's costmap.
# First the shipped grid's same combinations and its A*+DWA (the scan's costmap) meet the cloud grid's worlds they
# had not met, once (skipped when done), so that the report the grid writes sets both states side by side there.
retrain-cloud: build venv
	$(SETUP) && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/rest \
	  --only $(call seeds,sac_dense td3_dense ddpg_dense) astar_dwa --test-worlds low_obstacles sparse_dynamic crowd
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/cloud.yaml
# Domain randomisation: SAC-Dense x 3 seeds trained under config/perturb.yaml, tested as they are and perturbed,
# and the shipped runs evaluated perturbed beside them.
retrain-randomised: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/randomised.yaml
	$(SETUP) && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/rest \
	  --only $(call seeds,sac_dense) --test-worlds sparse+perturb cluttered+perturb

# The thesis's third test condition (issue 38) for the committed grids: every run of each grid, and A*+DWA (among
# movers' grid also its tracked variant), on corridors' 64 episodes, two grids side by side (one evaluation each at
# once). The grids that came later (memory, cloud) have corridors in their recipes.
evaluate-corridors: build
	$(SETUP) && { rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/thesis_method \
	  --test-worlds corridors && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/initial_zero \
	  --test-worlds corridors & first=$$!; rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/rest \
	  --test-worlds corridors && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/randomised \
	  --test-worlds corridors && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/dynamic \
	  --test-worlds corridors --baselines astar_dwa astar_dwa_tracked; second=$$?; wait $$first && test $$second = 0; }

# A grid's progress, and what a clone needs to resume it staged in git (commit it yourself): make status GRID=dynamic.
# Carry sparingly: a training run's replay buffer is ~0.2 KB a step, and each carry that replaces one adds it again
# to the history.
GRID ?= rest
status: build
	$(SETUP) && rosrun drl_nav experiments status --grid $(CURDIR)/config/grids/$(GRID).yaml
carry: build
	$(SETUP) && rosrun drl_nav experiments carry --grid $(CURDIR)/config/grids/$(GRID).yaml
# Several grids one after the other, each resumable as retrain-* is: make queue QUEUE="dynamic cloud randomised".
QUEUE ?= dynamic
queue: build venv
	for grid in $(QUEUE); do $(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/$$grid.yaml; done

# What a finished, picked run needs to be evaluated again elsewhere (brace-expanded by bash).
PICKED_RUN := config.yaml,evals.csv,episodes.csv,selected.pt,validation.csv

# The memory pilot (issue 38), on validation worlds only: recurrent and stacked SAC-Dense, seeds 0 and 1, beside the
# memoryless thesis-method runs, all scored on validation_corridors and validation_traps.
# The grid with memory trained among local minima (config/grids/memory_structures.yaml): the memory grid's five
# combinations x 3 seeds in train_structures at 220,000 steps, the pilots' choice on the corridor validation worlds.
retrain-memory-structures: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/memory_structures.yaml

# SAC-Dense with memory and the discount 0.995 (config/grids/memory_gamma.yaml): three seeds in train_structures,
# chosen on validation_cluttered (the recipe says how), tested once on every test world beside the grids without it.
retrain-memory-gamma: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/memory_gamma.yaml

pilot-memory: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/pilot_memory_gru.yaml
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/pilot_memory_stack.yaml
	mkdir -p results/pilots/memory_none
	for run in sac_dense_s0 sac_dense_s1; do mkdir -p results/pilots/memory_none/$$run && \
	  cp -n results/grids/thesis_method/$$run/{$(PICKED_RUN)} \
	    results/pilots/memory_none/$$run/; done
	$(SETUP) && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/pilots/memory_none --no-baseline \
	  --only sac_dense_s0 sac_dense_s1 --test-worlds validation_corridors validation_traps

# The training world of local minima (issue 38.3): the memory pilot's SAC-Dense trained in train_structures, scored
# on the corridor validation worlds beside the memory pilot's runs (config/grids/pilot_structures.yaml, its rule).
pilot-structures: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/pilot_structures.yaml

# The same runs at 220,000 steps (config/grids/pilot_structures_220k.yaml): here they were the 110,000-step pilot's
# runs resumed; a clone without runs/pilot_structures trains them from the start.
pilot-structures-220k: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/pilot_structures_220k.yaml

# The same SAC-Dense in train_partitions (config/grids/pilot_partitions.yaml): partitions whose doors move, on the
# corridor validation worlds only, by a rule written before its runs.
pilot-partitions: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/pilot_partitions.yaml

# The same SAC-Dense in train_structures with the discount 0.995 (config/grids/pilot_gamma.yaml): a longer horizon
# for the door search, on the corridor validation worlds only, by a rule written before its runs.
pilot-gamma: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/pilot_gamma.yaml

# The issue's held-back corridor and local-minimum figures are at a 1,000-step limit: their stand-in on the corridor
# validation worlds (no test world), SAC-Dense's three seeds of the thesis-method grid, the grid with memory and the
# shipped grid, and A*+DWA, each episode to at most 1,000 steps (a world key <world>@<steps>). It chooses nothing.
# It reads the three grids' published runs in results/grids/.
LONG := results/pilots/long_episodes
LONG_WORLDS := validation_corridors@1000 validation_traps@1000
pilot-long: build
	for grid in thesis_method memory rest; do for run in sac_dense_s0 sac_dense_s1 sac_dense_s2; do \
	  mkdir -p $(LONG)/$$grid/$$run && cp -n results/grids/$$grid/$$run/{$(PICKED_RUN)} \
	    $(LONG)/$$grid/$$run/; done; done
	$(SETUP) && for grid in thesis_method memory rest; do rosrun drl_nav experiments evaluate --runs $(CURDIR)/$(LONG)/$$grid \
	  $$([ $$grid = thesis_method ] || echo --no-baseline) --test-worlds $(LONG_WORLDS) || exit 1; done
	$(SETUP) && rosrun drl_nav experiments report --policies $(CURDIR)/$(LONG)/thesis_method \
	  --out $(CURDIR)/$(LONG)/report/results.md --test-worlds $(LONG_WORLDS) --compare $(CURDIR)/$(LONG)/memory \
	  $(CURDIR)/$(LONG)/rest --title "Pilot: SAC-Dense and A*+DWA on the corridor validation worlds at a 1,000-step limit"

# Estimates for the cluttered kind on validation_cluttered, which no pick reads (issue 38): the SAC-Dense seeds of the
# thesis-method grid and of the grid with memory, those of the structures and discount pilots, and A*+DWA, each
# evaluated once on its 32 episodes. It chooses nothing unless a pilot's rule names it. Needs make pilot-gamma.
CLUTTERED_KIND := results/pilots/cluttered_kind
CLUTTERED_FROM := grids/thesis_method grids/memory pilots/structures_220k pilots/gamma
estimate-cluttered: build
	for src in $(CLUTTERED_FROM); do for run in sac_dense_s0 sac_dense_s1 sac_dense_s2; do \
	  [ -d results/$$src/$$run ] || continue; \
	  mkdir -p $(CLUTTERED_KIND)/$$(basename $$src)/$$run && cp -n results/$$src/$$run/{$(PICKED_RUN)} \
	    $(CLUTTERED_KIND)/$$(basename $$src)/$$run/; done; done
	$(SETUP) && for src in $(CLUTTERED_FROM); do rosrun drl_nav experiments evaluate \
	  --runs $(CURDIR)/$(CLUTTERED_KIND)/$$(basename $$src) $$([ $$src = grids/thesis_method ] || echo --no-baseline) \
	  --test-worlds validation_cluttered || exit 1; done
	$(SETUP) && rosrun drl_nav experiments report --policies $(CURDIR)/$(CLUTTERED_KIND)/thesis_method \
	  --out $(CURDIR)/$(CLUTTERED_KIND)/report/results.md --test-worlds validation_cluttered \
	  --compare $(foreach src,$(wordlist 2,9,$(CLUTTERED_FROM)),$(CURDIR)/$(CLUTTERED_KIND)/$(notdir $(src))) \
	  --title "Estimates for the cluttered kind: SAC-Dense of two grids and two pilots, and A*+DWA, on validation_cluttered"

# The grid with memory (issue 38.4): the thesis's method with the memory the pilot chose (config/grids/memory.yaml),
# SAC with the three rewards, TD3 and DDPG with the dense one, 3 seeds each, beside the memoryless grids.
# Then the memoryless thesis-method runs of the same combinations meet the worlds with movers the memory grid is
# tested on, once (skipped when done), for its report's comparison there.
retrain-memory: build venv
	$(SETUP) && rosrun drl_nav experiments all --grid $(CURDIR)/config/grids/memory.yaml
	$(SETUP) && rosrun drl_nav experiments evaluate --runs $(CURDIR)/results/grids/thesis_method \
	  --only $(call seeds,sac_dense sac_sparse sac_slam td3_dense ddpg_dense) astar_dwa astar_dwa_tracked \
	  --test-worlds sparse_dynamic crowd --baselines astar_dwa astar_dwa_tracked

clean:
	rm -rf $(WS)/build $(WS)/devel $(WS)/install
