find_package(benchmark REQUIRED)
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE tec tec_warnings benchmark::benchmark)
if(TEC_WITH_PCL)
  # PCL's own PLY reader is the baseline the figures are compared with.
  target_compile_definitions(bench_io PRIVATE TEC_BENCH_PCL=1)
  target_include_directories(bench_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(bench_io PRIVATE ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES})
endif()

# A reduced run in ctest keeps the benchmarks building and running; the figures come from
# full runs (docs/benchmarks.md).
add_test(NAME bench.io_smoke COMMAND bench_io --benchmark_filter=/6000 --benchmark_min_time=0.01)

add_executable(bench_laplace bench_laplace.cpp)
target_link_libraries(bench_laplace PRIVATE tec tec_warnings benchmark::benchmark)
add_test(NAME bench.laplace_smoke COMMAND bench_laplace --benchmark_filter=/1500 --benchmark_min_time=0.01)

add_executable(laplace_accuracy laplace_accuracy.cpp)
target_link_libraries(laplace_accuracy PRIVATE tec tec_warnings)
add_test(NAME bench.laplace_accuracy_smoke COMMAND laplace_accuracy 3000)

add_executable(bench_eigs bench_eigs.cpp)
target_link_libraries(bench_eigs PRIVATE tec tec_warnings benchmark::benchmark)
add_test(NAME bench.eigs_smoke COMMAND bench_eigs "--benchmark_filter=/3000/|BasisPass/6000/100/(1|8)/" --benchmark_min_time=0.01)

add_executable(bench_cover bench_cover.cpp)
target_link_libraries(bench_cover PRIVATE tec tec_warnings benchmark::benchmark)
add_test(NAME bench.cover_smoke COMMAND bench_cover --benchmark_filter=/1500/ --benchmark_min_time=0.01)
# The notebook preset against the authors' loop, two starts of the cup judged at step 500 (the full
# figures: bench/notebook_agreement.py, docs/benchmarks.md): within ±0.02, as docs/benchmarks.md
# claims per start; skipped (exit 77, shown as such) without Open3D, the peer or the data.
find_program(TEC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.notebook_agreement_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/notebook_agreement.py $<TARGET_FILE_DIR:tec-cover>
                   --data ${CMAKE_SOURCE_DIR}/../shared/data --peer ${CMAKE_SOURCE_DIR}/../shared/peer --objects cup
                   --starts 0,3 --steps 500 --tolerance 0.02 --work ${CMAKE_CURRENT_BINARY_DIR}/notebook_agreement)
  set_tests_properties(bench.notebook_agreement_smoke PROPERTIES SKIP_RETURN_CODE 77)
endif()
# tec and the peer side by side, reduced to the cup's Laplacian and its 200 eigenpairs once: the
# eigenvalues of the same operator must agree (the figures: bench/side_by_side.py, in
# docs/benchmarks.md): within 1e-8 relative (5.5e-9 measured); skipped (exit 77) without the
# peer, Open3D or the data.
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.side_by_side_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/side_by_side.py --bin $<TARGET_FILE_DIR:tec-eigs>
                   --data ${CMAKE_SOURCE_DIR}/../shared/data --peer ${CMAKE_SOURCE_DIR}/../shared/peer --clouds cup
                   --work laplacian,eigs --repeats 1 --eigs 200 --max-eig-diff 1e-8)
  set_tests_properties(bench.side_by_side_smoke PROPERTIES SKIP_RETURN_CODE 77)
endif()
# Start-up and the default thread count (bench/startup.py; figures in docs/benchmarks.md): one
# repeat of this build on a small cloud.
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.startup_smoke COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/startup.py
                                            --new $<TARGET_FILE_DIR:tec-info> --smoke)
endif()
# tec-bag log against the rosbag + numpy + h5py import a lab writes, 3 s of a 1 kHz run once:
# the two logs must agree (the figures: bench/bag_import.py, docs/benchmarks.md); skips without
# Debian's python3-rosbag.
if(TEC_SYSTEM_PYTHON AND TARGET tec-bag)
  add_test(NAME bench.bag_import_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bag_import.py --bin $<TARGET_FILE_DIR:tec-bag>
                   --seconds 3 --repeats 1 --work ${CMAKE_CURRENT_BINARY_DIR}/bag_import)
  set_tests_properties(bench.bag_import_smoke PROPERTIES SKIP_RETURN_CODE 77)
  # A plan out to ROS and back against python3-rosbag's (bench/plan_export.py): 300 steps once,
  # the two bags must hold the same plan.
  add_test(NAME bench.plan_export_smoke COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plan_export.py $<TARGET_FILE_DIR:tec-bag> --smoke)
  set_tests_properties(bench.plan_export_smoke PROPERTIES SKIP_RETURN_CODE 77)
endif()
# tec-eval --render's splat size on a development and two held-out surfaces, and its time on
# 1000 points; fails when the default leaves background showing through: over 0.1 % on the
# development surface (the rule the default was chosen by), over 1 % on the held-out ones (the
# disk of 8:1 density keeps 0.76 %, docs/benchmarks.md).
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.render_study_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/render_study.py --bin $<TARGET_FILE_DIR:tec-eval>
                   --quick --repeats 1 --timing-points 1000 --factors 0.6,1.2 --max-speckle-dev 0.1 --max-speckle 1.0)
  set_tests_properties(bench.render_study_smoke PROPERTIES SKIP_RETURN_CODE 77)
  # The automatic view on a development and a held-out shape: it must show 90 % of the target
  # and of the path on the band (the old rule showed a third; bench/render_view_study.py).
  add_test(NAME bench.render_view_study_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/render_view_study.py --bin $<TARGET_FILE_DIR:tec-eval> --quick
                   --work ${CMAKE_CURRENT_BINARY_DIR}/render_view_study)
  set_tests_properties(bench.render_view_study_smoke PROPERTIES SKIP_RETURN_CODE 77)
endif()
# tec-geodesic on the development surfaces at 10,000 points: within 1 % of the analytic
# distance (bench/geodesic_study.py; the held-out figures and the time at 100,000 points are
# in docs/benchmarks.md).
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.geodesic_study_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/geodesic_study.py --bin $<TARGET_FILE_DIR:tec-geodesic> --quick
                   --work ${CMAKE_CURRENT_BINARY_DIR}/geodesic_study)
  set_tests_properties(bench.geodesic_study_smoke PROPERTIES SKIP_RETURN_CODE 77)
endif()
# Coverage on captures in pieces and on parts with creases, reduced: the development surfaces,
# two starts (bench/transit_study.py, bench/crease_study.py; the full tables are in
# docs/comparison.md). Each fails when the default does worse there than its baseline.
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.transit_study_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/transit_study.py --bin $<TARGET_FILE_DIR:tec-cover> --quick
                   --work ${CMAKE_CURRENT_BINARY_DIR}/transit_study)
  add_test(NAME bench.crease_study_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/crease_study.py --bin $<TARGET_FILE_DIR:tec-cover> --quick
                   --work ${CMAKE_CURRENT_BINARY_DIR}/crease_study)
  add_test(NAME bench.reach_study_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reach_study.py --bin $<TARGET_FILE_DIR:tec-track> --quick
                   --data ${TEC_SHARED_DATA})
  set_tests_properties(bench.transit_study_smoke bench.crease_study_smoke bench.reach_study_smoke PROPERTIES SKIP_RETURN_CODE 77)
endif()
# Lanczos against the block solver, and the block solver's floor (the figures:
# bench/eigs_block.py, in docs/benchmarks.md), reduced to a 3,000-point sphere and 30 pairs
# once: the two solvers' eigenvalues must agree within 1e-9 relative.
if(TEC_SYSTEM_PYTHON)
  add_test(NAME bench.eigs_block_smoke
           COMMAND ${TEC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/eigs_block.py --bin $<TARGET_FILE_DIR:tec-eigs>
                   --bench-eigs $<TARGET_FILE:bench_eigs> --clouds sphere3k --k 30 --repeats 1 --quick
                   --work ${CMAKE_CURRENT_BINARY_DIR}/eigs_block)
endif()
