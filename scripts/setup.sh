#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: install what is missing, build, then run a job.
#   scripts/setup.sh run [restock run options]         -> the main job: the task on the default scenario
#   scripts/setup.sh render [restock render options]   -> what the sensors see on the default scenario
#   scripts/setup.sh test                              -> the whole test suite (ctest)
#   scripts/setup.sh build                             -> set-up and build only
#   scripts/setup.sh fuzz [RUNS] [TARGET...]           -> the libFuzzer targets (scripts/fuzz.sh)
#   scripts/setup.sh sanitize [ctest options]          -> core, sim and batch tests under ASan + UBSan
#   scripts/setup.sh tsan [gtest options]              -> the tests of OpenMP loops under TSan (clang)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RESTOCK_BUILD_DIR:-$repo/build}"
job="${1:-run}"
shift || true
# ccache keys on paths relative to the checkout, so a clone in another folder (CI's) reuses what
# a build of the same sources elsewhere compiled; debug info keeps relative paths. The sloppiness
# lets ccache cache the units that use precompiled headers (CMakeLists.txt).
export CCACHE_BASEDIR="$repo" CCACHE_NOHASHDIR=1
export CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime

# Debian packages the project builds and runs against (nothing else is ever downloaded).
packages=(
  cmake g++ make ninja-build pkg-config ccache
  libmujoco-dev libosmesa6-dev
  libeigen3-dev libpcl-dev mpi-default-dev libompl-dev libfcl-dev liboctomap-dev
  libnlopt-cxx-dev liborocos-kdl-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libstb-dev libgtest-dev
  libavcodec-dev libavformat-dev libswscale-dev
  libsqlite3-dev libboost-dev zlib1g-dev
)
# What only the tests need: a real browser for the HTML report, a real Slurm for the batch shards.
test_packages=(chromium slurm-wlm munge)
[ "$job" = test ] && packages+=("${test_packages[@]}")
[ "$job" = sanitize ] && packages+=("${test_packages[@]}")
# What only the fuzz targets need: clang and its libFuzzer and sanitizer runtimes.
fuzz_packages=(clang libclang-rt-dev)
[ "$job" = fuzz ] && packages+=("${fuzz_packages[@]}")
# What only the ThreadSanitizer job needs: clang, LLVM's OpenMP runtime and its Archer tool.
[ "$job" = tsan ] && packages+=(clang libomp-14-dev)

# ThreadSanitizer: a small clang build of the tests of our OpenMP loops (tests/tsan/), run with
# 4 threads and Archer, so that TSan sees libomp's barriers.
run_thread_sanitized_tests() {
  local tsan_build="${RESTOCK_TSAN_BUILD_DIR:-$repo/build-tsan}"
  cmake -S "$repo/tests/tsan" -B "$tsan_build" $(generator "$tsan_build") -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$tsan_build" -j "$(nproc)"
  cd "$repo"
  OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so OMP_NUM_THREADS=4 \
  TSAN_OPTIONS="halt_on_error=1:suppressions=$repo/tests/sanitizers/tsan.supp" \
    "$tsan_build/omp_tsan" "$@"
}

# Ninja for a new build folder: it keeps both cores busy across targets where make waits at each
# library, about 35 s off a cold build. A folder configured before keeps its generator.
generator() {
  [ -f "$1/CMakeCache.txt" ] || echo "-GNinja"
}

install_missing() {
  local t0=$SECONDS
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
  echo "setup: installed ${#missing[@]} packages in $((SECONDS - t0)) s" >&2
}

# Builds only what the job runs: `run` and `render` need the restock binary alone, `test` every
# test and benchmark, `build` everything. Each step's time goes to stderr.
configure_and_build() {
  local targets=()
  case "$job" in run|render) targets=(--target restock) ;; esac
  local t0=$SECONDS
  cmake -S "$repo" -B "$build" $(generator "$build") -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j "$(nproc)" "${targets[@]}"
  echo "setup: built ${targets[*]:-everything} in $((SECONDS - t0)) s" >&2
}

# AddressSanitizer + UndefinedBehaviorSanitizer: its own tree, the core, sim, batch and link tests
# (the CLI tests run the restock binary, and the regression batch is a batch of whole runs; both
# stay in the plain build). Any report fails the test that made it (docs/reliability.md,
# "Sanitizers"). Every module's own tests run here; left out are the slowest end-to-end cases,
# each of which the plain job runs and whose code other cases here cover (ASan's times, 2 cores):
#   BaselinesTest.Vfh...            507 s  the VFH baseline on a whole scene (LocalFeatures... runs)
#   FaultInjectionTest.AKnocked...  191 s  and ARandomTime... 164 s: whole task turns (the other
#                                          fault cases, each a turn, run)
#   TaskRunTest.TheSameSeed...      a whole turn twice beside busy threads: determinism, which ASan
#                                   cannot change (the six-axis turn runs)
#   FaultInjectionTest.ADead..., AStuck..., AProductPulled..., ANeighbourPushed...: whole turns
#                                   (about 150 s each; the first-moved watch runs in every turn); their
#                                   hooks run directly in MujocoBackendTest.FaultHooksAct..., and
#                                   the link-loss and depth-dropout turns run
#   PlanningSceneTest.Unreachable... 640 s: ten task plans exhausting their IK (the IK and planner
#                                   tests cover that code); TheCarryKeeps...: two task plans with
#                                   RRTConnect (20 s plain; the tilt bound's own tests run);
#                                   TheCarryKeepsTheWeight...: the same for the hold bound (11 s
#                                   plain; HeldLoadTest and the hold bound's validity and planner
#                                   tests run)
#   TaskRunTest.ATargetHidden...    two whole runs of two targets (20 s plain); the retry loop runs
#                                   in the depth-dropout turn, whose target is tried again
#   TaskRunTest.TheSixAxisArm...    79 s: a whole task on the six-axis arm (its chain and IK tests
#                                   run; the fault turns run the task's code)
#   ReachMapTest.AProductBeyond...  16 s plain: every grasp of a product out of reach exhausts its
#                                   IK (the map's other tests run the same code)
#   SceneDrawTest.ADrawTheArm...    9 s plain: two reach checks whose rejected draw exhausts every
#                                   grasp's IK (the other scene-draw tests run the same code)
#   SceneDrawTest.AStockDraw...     15 s plain: four reach checks of the randomised bench scene
#                                   (the randomisation's redraw is tested on its own too)
#   PerceptionTruthTest.AGood...    12 s plain: the default scene perceived, F twice (the edge-on
#                                   perception test runs the same code)
# and the served cell's tests (a cell keeps wall-clock time, which physics under ASan cannot).
sanitize_skip="cli_tests|NOT_BUILT|RegressionBatch|ReachMapTest.AProductBeyondReachIsRefusedWithTheReason|SceneDrawTest.ADrawTheArmCannotWorkIsDrawnAgain|PlanningSceneTest.UnreachablePlaceIsAnErrorNamingThePhase|RobotServerTest|TaskRunTest.TheWholeTaskRunsOverTheLink"
sanitize_skip+="|BaselinesTest.VfhFindsEachProductOfASimpleSceneAndItsPose|FaultInjectionTest.AKnockedCameraMeansNotLocalizedOrNotRecognized"
sanitize_skip+="|FaultInjectionTest.ARandomTimeIsDrawnFromTheSeed|TaskRunTest.TheSameSeedGivesTheSameRecordOnASlowedMachine"
sanitize_skip+="|FaultInjectionTest.ADeadProximitySensorStopsTheArm|FaultInjectionTest.AStuckProximitySensorIsCaught"
sanitize_skip+="|FaultInjectionTest.AProductPulledOutOfTheGraspIsDropped|TaskRunTest.TheSixAxisArmPicksAndPlacesThroughTheWholeTask"
sanitize_skip+="|TaskRunTest.ATargetHiddenBehindAnotherIsTriedAgainAfterIt"
sanitize_skip+="|FaultInjectionTest.ANeighbourPushedDuringTheTurnIsNamedWithThePhase|PlanningSceneTest.TheCarryKeepsTheProductWithinTheTiltAskedFor"
sanitize_skip+="|PlanningSceneTest.TheCarryKeepsTheWeightWhereThePadsHoldIt"
sanitize_skip+="|SceneDrawTest.AStockDrawThatLeavesNoRowIsDrawnAgain|PerceptionTruthTest.AGoodTrianglePoseIsKeptAsFound"
# The bench scenes' recognitions (18 models, 11 clusters) take 1.5-3 min each under ASan; their
# segmentation test stays, and the pipeline's code runs under ASan in the tests above.
sanitize_skip+="|BenchScenePerceptionTest.RecognizeTarget"
# Wall-time budgets: how far past its budget a planner stops is the machine's timing, which ASan
# slows unevenly (a TRRT call ended 35 ms past, over the test's 15 ms slack); the plain job runs them.
sanitize_skip+="|StopsWithinOneCheckOfItsBudget|StompTest.StopsWithinOneCheckOfItsDeadline"
run_sanitized_tests() {
  local asan_build="${RESTOCK_SANITIZE_BUILD_DIR:-$repo/build-asan}"
  cmake -S "$repo" -B "$asan_build" $(generator "$asan_build") -DCMAKE_BUILD_TYPE=Release -DRESTOCK_SANITIZE=ON >/dev/null
  cmake --build "$asan_build" -j "$(nproc)" --target core_tests sim_tests batch_tests link_tests bench_tests
  cd "$asan_build"
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0" \
  LSAN_OPTIONS="suppressions=$repo/tests/sanitizers/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --output-on-failure -j "$(nproc)" -E "$sanitize_skip" "$@"
}

install_missing
[ "$job" = fuzz ] && exec "$repo/scripts/fuzz.sh" "$@"  # its own small clang build (tests/fuzz/)
if [ "$job" = sanitize ]; then run_sanitized_tests "$@"; exit; fi
if [ "$job" = tsan ]; then run_thread_sanitized_tests "$@"; exit; fi
configure_and_build

case "$job" in
  build) ;;
  run)
    out="$repo/out/run"
    "$build/restock" run --out "$out" "$@"
    echo "setup: result.json and pictures written to $out"
    ;;
  render)
    out="$repo/out/default"
    "$build/restock" render --out "$out" "$@"
    echo "setup: pictures and results written to $out"
    ;;
  test)
    cd "$build"
    ctest --output-on-failure -j "$(nproc)" "$@"
    ;;
  *) echo "setup: unknown job '$job' (run | render | test | build | fuzz | sanitize)" >&2; exit 2 ;;
esac
