# visforce: the two commands of the README, and a few more.
#   make reproduce   install missing dependencies, build the visforce command (Release), run the paper's
#                    scenarios into out/paper/, and the same loop on a real camera (a 1 kHz controller,
#                    cameras of 30-240 Hz with latency): camera_30hz, the report's table, the sweep,
#                    the stability margins of both gain sets at 30 Hz and their map, tune on camera_30hz for
#                    both objectives and their trade-off figure, and vision_30hz on
#                    the rendered camera (MuJoCo's offscreen renderer, OpenCV's detector) with its video
#   make test        install missing dependencies, build everything (tests too), run the suite through ctest
#   make test-slurm  the README's Slurm job array on a single-node Slurm started for the test (tests/slurm/)
#   make test-minimal the smallest configuration (no MuJoCo, no rendered camera, no Python package) in
#                    build-minimal/, its tests through ctest (docs/building.md)
# Each target installs the dependency groups it needs (scripts/install-deps.sh, docs/building.md);
# make deps installs them all.
# They use the build folder (BUILD, default build/): `make test` after `make reproduce` adds the tests.
JOBS  ?= 2
BUILD ?= build
CMAKE_FLAGS ?=

PAPER_SCENARIOS := paper_stability paper_l2_gain_a paper_l2_gain_b
TIMED := bash scripts/timed.sh out/paper/report_data/timings.tsv
# Each stage (configure, build, tests of a build folder) prints its wall time; .ci/run tabulates them.
STAGE := bash scripts/stage.sh
# Debian's interpreter, as CMake found it for the Python package (the one with its Debian modules).
CMAKE_PYTHON = $(shell sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' $(BUILD)/CMakeCache.txt)
# Ninja for a build folder configured afresh (one that exists keeps the generator it was made with).
generator = $(if $(wildcard $(1)/CMakeCache.txt),,-G Ninja)

FUZZ_TIME  ?= 300
FUZZ_SMOKE_TIME ?= 5
FUZZ_BUILD ?= build-fuzz

.PHONY: all deps build test test-sanitize test-tsan test-slurm test-minimal fuzz fuzz-smoke reproduce images docs test-docs bench clean

all: build

deps:
	@$(STAGE) deps bash scripts/install-deps.sh

# deps-GROUP+GROUP...: those groups of scripts/install-deps.sh, e.g. deps-build+test.
deps-%:
	@$(STAGE) "deps: $(subst +, ,$*)" bash scripts/install-deps.sh $(subst +, ,$*)

# The test executables at -O1 (VISFORCE_TEST_CXX_FLAGS), as in the sanitizer build: their bodies are
# thin, the -O3 libraries do the work, and -O1 compiles them in a quarter to a third less time.
$(BUILD)/CMakeCache.txt:
	$(STAGE) "release: configure" cmake -S . -B $(BUILD) $(call generator,$(BUILD)) -DCMAKE_BUILD_TYPE=Release \
	  -DVISFORCE_TEST_CXX_FLAGS=-O1 $(CMAKE_FLAGS)

build: deps-build+reproduce $(BUILD)/CMakeCache.txt
	$(STAGE) "release: build" cmake --build $(BUILD) -j$(JOBS)

# ctest starts the tests it knows to be longest first, from Testing/Temporary/CTestCostData.txt: a
# fresh build folder has none, and a long test met last keeps one core busy while the other idles
# (57 s of the sanitizer stage's 397). tests/ctest-costs/ holds the times of an earlier CI run as a
# first schedule; ctest's own file replaces it after the first run. Stale times only change the order.
seed_costs = mkdir -p $(1)/Testing/Temporary && test -f $(1)/Testing/Temporary/CTestCostData.txt || \
  cp tests/ctest-costs/$(2).txt $(1)/Testing/Temporary/CTestCostData.txt

test: deps-build+test build
	@$(call seed_costs,$(BUILD),release)
	$(STAGE) "release: tests" ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The same suite under AddressSanitizer and UndefinedBehaviorSanitizer, in a second build folder;
# without the Python package, whose extension the (uninstrumented) interpreter cannot load, the
# paper-scale reproductions (tests/CMakeLists.txt's VISFORCE_TEST_REPRODUCTIONS) and the installed
# package's test (VISFORCE_INSTALL), which checks the package's files, not the code (docs/ci.md).
# GCC, linked with lld (LLD_FLAGS): clang compiled this build in 0.9 times GCC's time, but the tests
# took twice GCC's CPU time under clang's ASan + UBSan (docs/ci.md). -g1: line tables for the sanitizers' stack traces, without
# the full debug information, which takes a quarter of the compile time. Everything at -O1, as ASan
# advises: the build took 541 s against 719 s with -O2 libraries, and the tests 165 s against 181 s.
# The test executables' own code leaves out UBSan's three checks of every pointer use (null,
# alignment, object-size: ASan reports a null dereference and an access out of bounds at run time);
# they made its compile 1.6 times as long (docs/ci.md). The libraries keep every check.
LLD_FLAGS = -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld
# The sanitizer build's executables are not position-independent (-no-pie): a PIE's start under ASan
# spent half its 0.15 s in the dynamic loader's relocations (and their page faults), and every test
# of the stage is a process of its own, with the command's processes beside them (docs/ci.md).
SANITIZE_LINK_FLAGS = -DCMAKE_EXE_LINKER_FLAGS="-fuse-ld=lld -no-pie" -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld
SANITIZE_TEST_FLAGS = -fno-sanitize=null,alignment,object-size
# Tests left out of the sanitizer stage (docs/ci.md); make test runs them all. Five whose time is one
# computation repeated (a gain search, a sweep killed twenty times, a worst-case search, a certified
# box: 114 s of the stage's 824 s of CPU), whose code runs in the tests of the same parts that stay
# (TuneChain's other four, ChainCertify, SweepTest.KilledAndRestarted, WorstCaseChain on the two-link
# arm, the CLI's other URDF-arm commands). Six whose time is another program's, which the sanitizers
# do not see (gnuplot drawing every figure and the arm's GIF, Mesa's llvmpipe rendering a URDF arm's
# runs; 66 s of CPU), whose code of ours runs in the other Plot and RenderedCamera tests; and
# TuneChain's γ sample, a second tune of the same arm; report.html opened in Chromium (Chromium's
# time; the report's writing runs in the other Report tests) and a second sweep refused on a folder
# in use (its time is the first sweep's runs, the sweep tests' own). The browser test (view.browser)
# is not built there: its time is Chromium's.
SANITIZE_SKIP = ^(CliUrdfArm\.TuneWritesEachJointsGainsAndTheTunedScenarioCertifies|CliUrdfArm\.CertifyGatesOnTheKnownLoopsCertificate|SweepTest\.TwentyKillsAndResumesEndWithTheUninterruptedSweep|WorstCaseChain\.OnTheThreeLinkArmTheLowerBoundStaysBelowTheCertifiedGamma|TuneChain\.TheDelayMarginIsChainMarginsOfTheTunedScenarioAndKeepsItsBounds|Plot\.EveryFigureIsAValidPngAndSvgOfItsSize|Plot\.ArmGifIsAnAnimationWithAFrameEveryTwentyFifthOfASecond|ReportUrdfArm\.EmbedsEveryFigurePlotDrewAndNamesTheArm|RenderedCamera\.OnAThreeLinkArmMujocosLoopOnRenderedFramesFollowsTheTarget|RenderedCamera\.OnTheTwoLinkUrdfMujocosRenderedRunIsTheClosedFormArmsOne|RenderedCamera\.OnTheTwoLinkUrdfTheRenderedRunIsTheClosedFormArmsOne|TuneChain\.ItsGammasAreCertifysOverTheSameSample|Report\.HtmlOpensInChromiumWithEveryImageLoaded|SweepTest\.ASecondSweepOnAFolderInUseIsRefusedAtOnce)$$
test-sanitize: deps-build+test+sanitize
	$(STAGE) "sanitize: configure" cmake -S . -B build-sanitize $(call generator,build-sanitize) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVISFORCE_SANITIZE=ON -DVISFORCE_WITH_PYTHON=OFF $(SANITIZE_LINK_FLAGS) \
	  -DVISFORCE_TEST_REPRODUCTIONS=OFF -DVISFORCE_INSTALL=OFF \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DVISFORCE_TEST_CXX_FLAGS="$(SANITIZE_TEST_FLAGS)"
	$(STAGE) "sanitize: build" cmake --build build-sanitize -j$(JOBS)
	@$(call seed_costs,build-sanitize,sanitize)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  $(STAGE) "sanitize: tests" ctest --test-dir build-sanitize --output-on-failure -j$(JOBS) -E '$(SANITIZE_SKIP)'

# The tests of the parallel parts (tests/CMakeLists.txt's VISFORCE_TSAN_TESTS: sweeps, the stress test,
# the worst-case search, the margins map) under ThreadSanitizer, in a third build folder that builds
# only them; without the Python package, for the same reason as above, and without the vision layer
# and the viewer, which none of them uses. A report fails its test.
# Compiled with clang, linked with lld: it builds in half GCC's time and its runs are faster too.
test-tsan: deps-build+test+sanitize
	CC=clang CXX=clang++ $(STAGE) "tsan: configure" cmake -S . -B build-tsan $(call generator,build-tsan) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVISFORCE_TSAN=ON -DVISFORCE_WITH_PYTHON=OFF -DVISFORCE_WITH_VISION=OFF \
	  -DVISFORCE_WITH_VIEW=OFF $(LLD_FLAGS) \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"
	$(STAGE) "tsan: build" cmake --build build-tsan -j$(JOBS)
	TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/tsan.supp" \
	  $(STAGE) "tsan: tests" ctest --test-dir build-tsan -L tsan --output-on-failure -j$(JOBS)

# The README's Slurm job array and merge (examples/slurm/) on a single-node Slurm started in a
# temporary folder; needs only the command.
test-slurm: deps-build+slurm $(BUILD)/CMakeCache.txt
	$(STAGE) "slurm: build" cmake --build $(BUILD) -j$(JOBS) --target visforce_cli
	VISFORCE_CLI=$(BUILD)/visforce $(STAGE) "slurm: test" bash tests/slurm/test_slurm.sh

# The smallest configuration (docs/building.md): core, sim, analysis, io, run, sweep, report and the
# command, without the robot, mujoco and vision layers or the Python package, in build-minimal/. KDL,
# urdfdom, MuJoCo and pybind11 are made unfindable, so that the configure fails if anything still asks for them. Its tests
# are those whose code differs there (run, cli, sweep: the refusals, the plants and cameras left out)
# and the installed package's; the other layers compile to the same code as in make test's build,
# whose tests they keep (the whole minimal suite built 3.7 times as long, docs/ci.md). Everything at
# -O1: the configuration is what is checked, and -O3's code is make test's.
MINIMAL_FLAGS = -DVISFORCE_WITH_URDF=OFF -DVISFORCE_WITH_MUJOCO=OFF -DVISFORCE_WITH_VISION=OFF -DVISFORCE_WITH_PYTHON=OFF -DVISFORCE_WITH_VIEW=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_orocos_kdl=ON -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON -DVISFORCE_TEST_LAYERS=run,cli,sweep
test-minimal: deps-build+test
	$(STAGE) "minimal: configure" cmake -S . -B build-minimal $(call generator,build-minimal) -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DVISFORCE_TEST_CXX_FLAGS=-O1 $(MINIMAL_FLAGS) $(CMAKE_FLAGS)
	$(STAGE) "minimal: build" cmake --build build-minimal -j$(JOBS)
	$(STAGE) "minimal: tests" ctest --test-dir build-minimal --output-on-failure -j$(JOBS)

# Coverage-guided fuzzing (docs/fuzzing.md): the fuzz targets of fuzz/ built with clang, libFuzzer,
# ASan and UBSan in FUZZ_BUILD, each run FUZZ_TIME seconds, JOBS at a time; fails on any finding.
fuzz: deps-build+fuzz
	JOBS=$(JOBS) bash scripts/fuzz.sh build $(FUZZ_BUILD)
	bash scripts/fuzz.sh run $(FUZZ_BUILD) $(FUZZ_TIME) $(JOBS)

# CI's: each target FUZZ_SMOKE_TIME seconds from the committed corpus and the regression inputs, two at a
# time (the campaign itself is make fuzz's).
fuzz-smoke: deps-build+fuzz
	JOBS=$(JOBS) bash scripts/fuzz.sh build $(FUZZ_BUILD)
	$(STAGE) "fuzz: run" bash scripts/fuzz.sh run $(FUZZ_BUILD) $(FUZZ_SMOKE_TIME) 2

# Only the command it runs: the tests are `make test`'s.
reproduce: deps-build+reproduce $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS) --target visforce_cli
	@mkdir -p out/paper/report_data
	@rm -f out/paper/report_data/timings.tsv
	@for s in $(PAPER_SCENARIOS); do \
	  $(TIMED) "run $$s" ./$(BUILD)/visforce run scenarios/$$s.yaml --out out/paper/$$s || exit $$?; \
	done
	@# The same scenarios on the MuJoCo plant; summary.json compares them with the analytic plant.
	@for s in $(PAPER_SCENARIOS); do \
	  $(TIMED) "run $$s on MuJoCo" ./$(BUILD)/visforce run scenarios/$$s.yaml --set simulation.plant=mujoco \
	    --out out/paper/$${s}_mujoco || exit $$?; \
	done
	@# Figs. 6 and gamma_map need the implementable loop (target velocity unknown) and the certificates.
	@# Gain B's certificate does not hold over the region at its gamma (certify exits 4, certificate.json
	@# written): the report shows it; Gain A's must hold.
	@for s in paper_l2_gain_a paper_l2_gain_b; do \
	  $(TIMED) "run $$s, target velocity unknown" ./$(BUILD)/visforce run scenarios/$$s.yaml \
	    --set controller.target_velocity=unknown --out out/paper/$${s}_unknown || exit $$?; \
	  $(TIMED) "run $$s, target velocity estimated" ./$(BUILD)/visforce run scenarios/$$s.yaml \
	    --set controller.target_velocity=estimated --out out/paper/$${s}_estimated || exit $$?; \
	  accept=0; [ $$s = paper_l2_gain_b ] && accept=4; \
	  $(TIMED) "certify $$s" --accept $$accept ./$(BUILD)/visforce certify scenarios/$$s.yaml --out out/paper/$$s \
	    || exit $$?; \
	done
	@# On a real camera: the 30 Hz scenario, the sampled runs of the report's table, the rate x latency sweep.
	@$(TIMED) "run camera_30hz" ./$(BUILD)/visforce run scenarios/camera_30hz.yaml --out out/paper/camera_30hz
	@rm -rf out/paper/sampled out/paper/camera_rate_latency
	@$(TIMED) "run the report's sampled runs (24: Gains A, B x 2 loops x 120, 60, 30 Hz x 0, 1 frame)" \
	  bash scripts/sampled-runs.sh ./$(BUILD)/visforce out/paper/sampled paper_l2_gain_a paper_l2_gain_b
	@# Both sweeps map where the sampled loop diverges: their diverged rows (status failed) are the data,
	@# so their sweep's 4 ("N of M rows failed", every row written) is accepted.
	@$(TIMED) "sweep camera_rate_latency (264 runs)" --accept 4 ./$(BUILD)/visforce sweep sweeps/camera_rate_latency.yaml \
	  --threads $(JOBS) --out out/paper/camera_rate_latency
	@$(TIMED) "plot sampling map" ./$(BUILD)/visforce plot --out out/paper --figures sampling_map \
	  out/paper/camera_rate_latency out/paper/paper_l2_gain_a out/paper/paper_l2_gain_a_unknown
	@# Estimating the target: the observer's scenarios, the runs of its table (both plants), the depth x latency sweep.
	@rm -rf out/paper/observer out/paper/observer_depth_latency
	@$(TIMED) "run observer_30hz, observer_sine_30hz" sh -c './$(BUILD)/visforce run scenarios/observer_30hz.yaml \
	  --out out/paper/observer_30hz >/dev/null && ./$(BUILD)/visforce run scenarios/observer_sine_30hz.yaml \
	  --out out/paper/observer_sine_30hz >/dev/null'
	@$(TIMED) "run the observer's table (30 runs: line, sine x 3 loops x 33, 100 ms, MuJoCo; depths; noise; the sine's floor)" \
	  bash scripts/observer-runs.sh ./$(BUILD)/visforce out/paper/observer
	@$(TIMED) "sweep observer_depth_latency (55 runs)" --accept 4 ./$(BUILD)/visforce sweep sweeps/observer_depth_latency.yaml \
	  --threads $(JOBS) --out out/paper/observer_depth_latency
	@$(TIMED) "plot the observer's estimate" ./$(BUILD)/visforce plot --out out/paper --figures observer \
	  out/paper/observer_30hz out/paper/observer_sine_30hz
	@# The rendered camera: vision_30hz (frames rendered and detected) and its twin on the model camera,
	@# into vision/ (the report's section "The rendered camera"), and the detected-against-model figure.
	@rm -rf out/paper/vision
	@$(TIMED) "run vision_30hz (rendered camera, with its video)" ./$(BUILD)/visforce run scenarios/vision_30hz.yaml \
	  --out out/paper/vision/vision_30hz
	@$(TIMED) "run vision_30hz on the model camera" ./$(BUILD)/visforce run scenarios/vision_30hz.yaml \
	  --set camera.source=model --out out/paper/vision/vision_30hz_model
	@$(TIMED) "run vision_30hz on MuJoCo (rendered camera)" ./$(BUILD)/visforce run scenarios/vision_30hz.yaml \
	  --set simulation.plant=mujoco --out out/paper/vision/vision_30hz_mujoco
	@$(TIMED) "run vision_30hz on MuJoCo, model camera" ./$(BUILD)/visforce run scenarios/vision_30hz.yaml \
	  --set simulation.plant=mujoco --set camera.source=model --out out/paper/vision/vision_30hz_mujoco_model
	@$(TIMED) "plot the rendered camera" ./$(BUILD)/visforce plot --out out/paper/vision --figures image_plane \
	  out/paper/vision/vision_30hz out/paper/vision/vision_30hz_model out/paper/vision/vision_30hz_mujoco
	@# The sampled loop's local stability (monodromy) and margins for both gain sets with the 30 Hz camera one
	@# frame late, into margins/ (the report's tables); the map with the sweep's simulated cells on it.
	@rm -rf out/paper/margins
	@$(TIMED) "margins paper_l2_gain_a (camera_30hz)" ./$(BUILD)/visforce margins scenarios/camera_30hz.yaml \
	  --out out/paper/margins/paper_l2_gain_a
	@# Gain B with the 30 Hz camera one frame late is unstable (rho > 1, the report's point): margins exits 4.
	@$(TIMED) "margins paper_l2_gain_b (30 Hz camera)" --accept 4 ./$(BUILD)/visforce margins scenarios/paper_l2_gain_b.yaml \
	  --set sensing.control_rate=1000 --set sensing.camera.rate=30 --set sensing.camera.latency=0.033 \
	  --out out/paper/margins/paper_l2_gain_b
	@$(TIMED) "margins observer_30hz (the estimated loop, predicted image)" ./$(BUILD)/visforce margins \
	  scenarios/observer_30hz.yaml --out out/paper/margins/observer_30hz
	@$(TIMED) "margins observer_30hz, depth 30 % long" ./$(BUILD)/visforce margins scenarios/observer_30hz.yaml \
	  --set controller.observer.depth=0.65 --out out/paper/margins/observer_30hz_depth0.65
	@$(TIMED) "plot stability map" ./$(BUILD)/visforce plot --out out/paper --figures stability_map \
	  out/paper/margins/paper_l2_gain_a out/paper/margins/paper_l2_gain_b out/paper/camera_rate_latency
	@# Tuning camera_30hz for each objective (ρ <= analysis.rho_max, 0.9 by default), into tune/, and the
	@# trade-off between the certified γ and the camera delay margin over both searches' points. Each
	@# search is sequential (about 13 s of CPU at the default budget): the two run side by side.
	@rm -rf out/paper/tune
	@$(TIMED) "tune camera_30hz, objectives gamma (loop unknown) and delay_margin (loop known), side by side" \
	  sh -c './$(BUILD)/visforce tune scenarios/camera_30hz.yaml --objective gamma --loop unknown \
	    --out out/paper/tune/camera_30hz_gamma > out/paper/tune_gamma.log & gamma=$$!; \
	  ./$(BUILD)/visforce tune scenarios/camera_30hz.yaml --objective delay_margin --loop known \
	    --out out/paper/tune/camera_30hz_delay_margin || exit $$?; wait $$gamma || exit $$?; cat out/paper/tune_gamma.log; \
	  rm -f out/paper/tune_gamma.log'
	@$(TIMED) "plot tradeoff" ./$(BUILD)/visforce plot --out out/paper --figures tradeoff \
	  out/paper/tune/camera_30hz_gamma out/paper/tune/camera_30hz_delay_margin
	@# Figures (MuJoCo runs, when there are any, are drawn next to the analytic ones) and the report.
	@$(TIMED) "plot Figs. 4, 5, passivity, torques, image plane" ./$(BUILD)/visforce plot --out out/paper \
	  --figures xi,s,passivity,torques,image_plane out/paper/paper_stability $$(ls -d out/paper/paper_stability_mujoco 2>/dev/null)
	@$(TIMED) "plot Fig. 6, gamma map" ./$(BUILD)/visforce plot --out out/paper --figures z,gamma_map \
	  $$(ls -d out/paper/paper_l2_gain_[ab] out/paper/paper_l2_gain_[ab]_unknown out/paper/paper_l2_gain_[ab]_estimated \
	    out/paper/paper_l2_gain_[ab]_mujoco 2>/dev/null) \
	  out/paper/sampled/paper_l2_gain_[ab]_30hz out/paper/sampled/paper_l2_gain_[ab]_30hz_1frame
	@$(TIMED) "plot arm animation and strobe" ./$(BUILD)/visforce plot --out out/paper --figures arm \
	  out/paper/paper_stability out/paper/paper_l2_gain_a
	@./$(BUILD)/visforce report out/paper --paper-notes docs/paper-notes.md

# The README's pictures (docs/images/), from what make reproduce drew: the arm's animation of Gain A
# (the target moving along the wall) and Fig. 5. Run after make reproduce; commit what changed.
images:
	@test -f out/paper/arm.gif -a -f out/paper/fig5_s.png || { echo "images: run make reproduce first"; exit 2; }
	cp out/paper/arm.gif out/paper/fig5_s.png docs/images/
	./$(BUILD)/visforce run scenarios/three_link_planar.yaml --out out/three_link_planar
	./$(BUILD)/visforce plot out/three_link_planar --out out/three_link_planar/figures
	cp out/three_link_planar/figures/arm_strobe.png docs/images/three_link_strobe.png
	./$(BUILD)/visforce run scenarios/panda_wall.yaml --out out/panda_wall
	./$(BUILD)/visforce plot out/panda_wall --figures s,arm --out out/panda_wall/figures
	cp out/panda_wall/figures/fig5_s.png docs/images/panda_wall_s.png
	cp out/panda_wall/figures/arm_strobe.png docs/images/panda_wall_strobe.png
	/usr/bin/python3 scripts/view_screenshot.py $(BUILD)/visforce scenarios/camera_30hz.yaml docs/images/view_camera_30hz.png

# The manual (docs/, scripts/docs.sh): one HTML site in $(BUILD)/docs/html/, with the command-line,
# C++ and Python references generated from the code and the tutorial notebook executed afresh;
# any warning of Doxygen or Sphinx fails it. test-docs opens every page in headless Chromium.
docs: deps-build+test+docs $(BUILD)/CMakeCache.txt
	$(STAGE) "docs: build the command and the package" cmake --build $(BUILD) -j$(JOBS) --target visforce_cli visforce_python
	$(STAGE) "docs: build the site" bash scripts/docs.sh $(BUILD) $(BUILD)/docs

test-docs: docs
	$(STAGE) "docs: every page in Chromium" $(CMAKE_PYTHON) tests/docs/check_site.py $(BUILD)/docs/html

bench: deps-build+bench
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DVISFORCE_BUILD_BENCH=ON -DVISFORCE_BUILD_TESTS=OFF
	cmake --build build-bench -j$(JOBS)
	./build-bench/bench/visforce_bench --benchmark_out=bench/results.json --benchmark_out_format=json \
	  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@# The rendered camera once more on OSMesa: a process renders with one GL backend.
	VISFORCE_GL=osmesa ./build-bench/bench/visforce_bench --benchmark_filter='BM_Render' \
	  --benchmark_out=bench/results_osmesa.json --benchmark_out_format=json \
	  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	@# The Python package: one PassivityController.update call, and visforce.run against run_scenario in C++.
	PYTHONPATH=build-bench/python $$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' build-bench/CMakeCache.txt) \
	  bench/python/bench_update.py
	PYTHONPATH=build-bench/python $$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' build-bench/CMakeCache.txt) \
	  bench/python/bench_run.py bench/results.json

clean:
	rm -rf $(BUILD) build-sanitize build-tsan build-minimal build-bench $(FUZZ_BUILD) out
