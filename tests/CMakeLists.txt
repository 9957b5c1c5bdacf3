find_package(GTest REQUIRED)
include(GoogleTest)

set(TEC_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The paper's clouds (tests skip when absent)")
set(TEC_TESTDATA "${PROJECT_SOURCE_DIR}/testdata")

add_executable(tec_unit_tests
  unit/test_ply.cpp
  unit/test_h5.cpp
  unit/test_cloud_io.cpp
  unit/test_atomic.cpp
  unit/test_synth.cpp
  unit/test_kdtree.cpp
  unit/test_pieces.cpp
  unit/test_geodesic.cpp
  unit/test_diff.cpp
  unit/test_strings.cpp
  unit/test_pool.cpp
  unit/test_laplace.cpp
  unit/test_filters.cpp
  unit/test_spectral.cpp
  unit/test_lanczos.cpp
  unit/test_block_krylov.cpp
  unit/test_target.cpp
  unit/test_coverage.cpp
  unit/test_eval.cpp
  unit/test_figures.cpp
  unit/test_collect.cpp
  unit/test_view.cpp
  unit/test_cga.cpp
  unit/test_robot.cpp
  unit/test_reach.cpp
  unit/test_controller.cpp
  unit/test_commands.cpp
  unit/test_config_file.cpp
)
# Orocos KDL (found with the dependencies): an independent check of the robot kinematics.
target_link_libraries(tec_unit_tests PRIVATE tec tec_warnings GTest::gtest_main PkgConfig::CAIRO ${orocos_kdl_LIBRARIES})
target_include_directories(tec_unit_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(tec_unit_tests PRIVATE
  TEC_SHARED_DATA="${TEC_SHARED_DATA}" TEC_TESTDATA="${TEC_TESTDATA}" TEC_SHARE="${PROJECT_SOURCE_DIR}/share/tec")
gtest_discover_tests(tec_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
# Test files each keep their helpers in an anonymous namespace (sphere(), prepared(), …): they
# compile file by file in a unity build too.
set_target_properties(tec_unit_tests PROPERTIES UNITY_BUILD OFF)
# The headers every test file parses, once: about half of a test file's compile time.
target_precompile_headers(tec_unit_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/SparseCore> <nlohmann/json.hpp>
                          <string> <vector> <map> <functional> <filesystem>)

# CLI behaviour: runs the installed-to-be binaries as a user would.
add_executable(tec_cli_tests cli/test_cli.cpp cli/test_cli_target.cpp cli/test_cli_cover.cpp cli/test_cli_eval.cpp cli/test_cli_track.cpp cli/test_cli_reach.cpp cli/test_cli_collect.cpp cli/test_cli_view.cpp cli/test_cli_hostile.cpp cli/test_cli_untrusted.cpp cli/run.cpp)
target_link_libraries(tec_cli_tests PRIVATE tec tec_warnings GTest::gtest_main util)
add_dependencies(tec_cli_tests ${TEC_TOOLS})
string(REPLACE ";" "," tec_tools_built "${TEC_TOOLS}")
target_compile_definitions(tec_cli_tests PRIVATE TEC_TOOLS_BUILT="${tec_tools_built}"
  TEC_BIN_DIR="$<TARGET_FILE_DIR:tec-info>" TEC_SHARED_DATA="${TEC_SHARED_DATA}" TEC_TESTDATA="${TEC_TESTDATA}"
  TEC_SHARE="${PROJECT_SOURCE_DIR}/share/tec")
if(tec_hdf5_archive)
  target_compile_definitions(tec_cli_tests PRIVATE TEC_STATIC_HDF5=1)
endif()
# tec-bag's tests write their bags with Debian's rosbag C++ API (built when tec-bag is).
if(TARGET tec_bag)
  target_sources(tec_cli_tests PRIVATE cli/test_cli_bag.cpp cli/test_cli_untrusted_bag.cpp)
  target_link_libraries(tec_cli_tests PRIVATE tec_bag)
endif()
gtest_discover_tests(tec_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
set_target_properties(tec_cli_tests PROPERTIES UNITY_BUILD OFF)
target_precompile_headers(tec_cli_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> <string> <vector> <filesystem>)
if(TEC_SANITIZE)
  # The CLI tests only start tools and read their outputs: unoptimized, they compile in half
  # the time under the sanitizers and run as fast (the tools are the optimized build's).
  target_compile_options(tec_cli_tests PRIVATE -O0)
  # Under ASan a fault inside a library is a report and exit 1, not a signal, and the child
  # that reads untrusted files has no memory allowance (ASan reserves terabytes of shadow).
  target_compile_definitions(tec_cli_tests PRIVATE TEC_SANITIZED=1)
endif()

# Golden files: each case's output compared with testdata/golden by tec-diff.
# Regenerate with: scripts/regen-goldens.sh
file(STRINGS golden/cases.txt TEC_GOLDEN_LINES REGEX "^[a-z]")
foreach(line ${TEC_GOLDEN_LINES})
  string(REGEX MATCH "^[^ ]+" case "${line}")
  add_test(NAME golden.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/run.sh check ${case} $<TARGET_FILE_DIR:tec-info>
                   ${CMAKE_CURRENT_BINARY_DIR}/golden-out)
endforeach()

# The golden files themselves against what they should be, computed without tec (analytic
# geometry and spectra, scipy's eigensolver, the reference package's operator).
if(TEC_SYSTEM_PYTHON)
  add_test(NAME golden.anchors COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden/anchors.py ${TEC_TESTDATA}/golden)
  add_test(NAME golden.anchors_reference COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden/anchors.py
                                                 ${TEC_TESTDATA}/golden --peer ${PROJECT_SOURCE_DIR}/../shared/peer)
  set_tests_properties(golden.anchors golden.anchors_reference PROPERTIES SKIP_RETURN_CODE 77)
endif()

add_test(NAME golden.harness_detects_differences
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/selftest.sh $<TARGET_FILE_DIR:tec-info> ${CMAKE_CURRENT_BINARY_DIR}/golden-self)

# Python users read our HDF5 with h5py + scipy (Debian's python3-h5py, python3-scipy).
add_executable(tec_h5_interop python/h5_interop.cpp)
target_link_libraries(tec_h5_interop PRIVATE tec tec_warnings)
find_program(TEC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TEC_SYSTEM_PYTHON)
  add_test(NAME python.h5_interop
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_h5_interop.py
                   $<TARGET_FILE:tec_h5_interop> $<TARGET_FILE_DIR:tec-info> ${CMAKE_CURRENT_BINARY_DIR}/python-out)
  set_tests_properties(python.h5_interop PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The paper's studies as one make (share/tec/experiments, the quick grid), and the same runs
# on a real single-node Slurm cluster started from Debian's daemons (needs root for them).
add_test(NAME experiments.make_quick
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/experiments/test_make.sh $<TARGET_FILE_DIR:tec-info> ${TEC_SHARED_DATA})
add_test(NAME experiments.slurm COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh $<TARGET_FILE_DIR:tec-info>)
set_tests_properties(experiments.make_quick experiments.slurm PROPERTIES TIMEOUT 1200)

# tec-view's pages in headless Chromium (Debian's chromium, playwright-core from npm).
if(TARGET tec-view)
  add_test(NAME view.browser COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/view/run.sh $<TARGET_FILE_DIR:tec-info> ${CMAKE_CURRENT_BINARY_DIR}/view-test)
  set_tests_properties(view.browser PROPERTIES TIMEOUT 600)
endif()

# README's worked example from a robot's ROS bags (share/tec/examples/ros-bag.sh) and its numbers;
# skipped (77) without Debian's python3-rosbag.
if(TARGET tec-bag)
  add_test(NAME examples.ros_bag COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/examples/ros_bag.sh $<TARGET_FILE_DIR:tec-info>
                                         ${CMAKE_CURRENT_BINARY_DIR}/ros-bag-example)
  set_tests_properties(examples.ros_bag PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  # README's worked example from a capture to a motion stack (share/tec/examples/cup-plan.sh).
  add_test(NAME examples.cup_plan COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/examples/cup_plan.sh $<TARGET_FILE_DIR:tec-info>
                                          ${CMAKE_CURRENT_BINARY_DIR}/cup-plan-example)
  set_tests_properties(examples.cup_plan PROPERTIES TIMEOUT 900)
  # A plan exported by tec-bag, read by ROS's Python rosbag and by @mcap/core (npm): exit 77
  # without python3-rosbag or npm.
  add_test(NAME bag.plan_independent_readers COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ros2/plan_readers.sh $<TARGET_FILE_DIR:tec-info>
                                                     ${CMAKE_CURRENT_BINARY_DIR}/plan-readers)
  set_tests_properties(bag.plan_independent_readers PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# cmake --install to a prefix that is then moved: the tools find their data relative to
# themselves, and a program outside tec builds with find_package(tec) and with pkg-config.
add_test(NAME install.relocated
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install-test)
set_tests_properties(install.relocated PROPERTIES TIMEOUT 600)

# The floors (docs/architecture.md): no file includes a header of a floor its target does not
# link (the same check runs at configure time), and the check itself catches one that does.
add_test(NAME lint.floors COMMAND ${CMAKE_COMMAND} -DTEC_FLOOR_MANIFEST=${TEC_FLOOR_MANIFEST}
                                  -DTEC_FLOOR_ROOT=${PROJECT_SOURCE_DIR}/lib -P ${PROJECT_SOURCE_DIR}/cmake/check_floors.cmake)
add_test(NAME lint.floors_selftest COMMAND ${CMAKE_COMMAND} -DCHECK=${PROJECT_SOURCE_DIR}/cmake/check_floors.cmake
                                           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/floors-selftest -P ${CMAKE_CURRENT_SOURCE_DIR}/lint/floors_selftest.cmake)
set_tests_properties(lint.floors lint.floors_selftest PROPERTIES LABELS lint)

# No function in lib/ over 80 lines without a comment saying why (tests/lint/function_length.py).
if(TEC_SYSTEM_PYTHON)
  add_test(NAME lint.function_length COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lint/function_length.py ${PROJECT_SOURCE_DIR}/lib)
  add_test(NAME lint.function_length_selftest COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/lint/function_length_selftest.sh
                                                      ${CMAKE_CURRENT_SOURCE_DIR}/lint/function_length.py ${CMAKE_CURRENT_BINARY_DIR}/function-length-selftest)
  set_tests_properties(lint.function_length lint.function_length_selftest PROPERTIES LABELS lint)
endif()

# The longest tests start first (their seconds in the release stage here): on a fresh tree
# ctest knows no times and would start them in the order above, last.
foreach(spec "experiments.make_quick;130" "experiments.slurm;110" "view.browser;75" "examples.cup_plan;45" "examples.ros_bag;15")
  list(GET spec 0 name)
  list(GET spec 1 seconds)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${seconds})
  endif()
endforeach()
