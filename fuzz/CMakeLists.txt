# libFuzzer targets; configure with CC=clang CXX=clang++ -DTEC_BUILD_FUZZERS=ON.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TEC_BUILD_FUZZERS needs clang (libFuzzer): CC=clang CXX=clang++")
endif()
set(TEC_FUZZ_SECONDS 30 CACHE STRING "How long each fuzz smoke test runs in ctest")
set(TEC_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined)
# The floors the fuzzers read through are compiled with coverage instrumentation too, so the
# fuzzer sees inside the readers (libhdf5, assimp, PCL, urdfdom and CLI11's headers-only parts in
# tec are what they are). The others (geometry, cga, synth, plot, view, the commands…) are left
# out: no fuzzer enters them, and the unit and CLI tests this build also runs pay for every
# instrumented comparison.
foreach(f core io_base io cli bag laplace spectral target coverage robot eval)
  if(TARGET tec_${f})
    target_compile_options(tec_${f} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
endforeach()
foreach(module tec_pcd tec_mesh)
  if(TARGET ${module})
    target_compile_options(${module} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
endforeach()
enable_testing()
math(EXPR TEC_FUZZ_TIMEOUT "${TEC_FUZZ_SECONDS} * 2 + 60")

# tec_fuzzer(NAME LIB [MALLOC_MB]): fuzz_NAME from fuzz_NAME.cpp linked to LIB, and the
# ctest fuzz.NAME. Bounded memory and time: a header that lies about its counts must not make
# us allocate. libFuzzer adds what it finds to its first corpus folder: one in the build tree,
# so the source tree's seed corpus (the second) stays as committed.
# Extra arguments go to libFuzzer (e.g. -runs=0: replay the corpus only, no mutation).
function(tec_fuzzer name lib malloc_mb)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${TEC_FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${TEC_FUZZ_FLAGS})
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name} -max_total_time=${TEC_FUZZ_SECONDS} -rss_limit_mb=1024 -malloc_limit_mb=${malloc_mb}
                   -max_len=65536 -timeout=10 -print_final_stats=1 ${ARGN} ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT ${TEC_FUZZ_TIMEOUT})
endfunction()

tec_fuzzer(ply tec_io_base 256 -seed=1 -runs=300000)
# Readers of the full library: HDF5 (file images), XYZ/CSV/OBJ/OFF/STL, PCD, JSON summaries,
# URDF, replay logs, config files.
# Where tec's own code is all there is to find (JSON, config files), ctest explores, from a
# fixed seed and for a fixed number of inputs: the same inputs on every machine, so CI does
# not pass or fail by luck (a slower machine stops at the time bound, within that prefix).
foreach(name json config)
  tec_fuzzer(${name} tec 512 -seed=1 -runs=30000)
endforeach()
# Where the readers hand over to libraries that are not hardened — libhdf5 1.10.8, PCL 1.13,
# assimp 5.2, urdfdom 3.0 crash or leak on mutated input within seconds (fuzz/RESULTS.md,
# fuzz/findings) — tec reads HDF5, PCD and meshes once in a child process first
# (lib/tec/io/contain, h5_probe), which contains their crashes: ctest explores those too, for
# fewer inputs (each forks), without leak checks (the libraries leak on their error paths).
# URDF stays a replay of the corpus (tec's own files, the hostile ones, every fixed finding):
# urdfdom leaks on most mutations.
tec_fuzzer(urdf tec 512 -runs=0 -detect_leaks=0)
set_tests_properties(fuzz.urdf PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
foreach(spec "h5;300" "pcd;1000" "text;3000" "log;3000")
  list(GET spec 0 name)
  list(GET spec 1 runs)
  tec_fuzzer(${name} tec 512 -seed=1 -runs=${runs} -detect_leaks=0)
  set_tests_properties(fuzz.${name} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endforeach()
# The PCD and mesh modules are found through TEC_PLUGIN_DIR, set by the harness to this build's.
foreach(name pcd text)
  target_compile_definitions(fuzz_${name} PRIVATE TEC_FUZZ_PLUGIN_DIR="${PROJECT_BINARY_DIR}/lib/tec")
endforeach()
# ROS 2 bags: tec's own MCAP/CDR reader, uncontained, so it explores with leak checks, from a
# fixed seed (the three MCAP layouts of testdata/ros2 as seeds).
set(tec_fuzzers fuzz_ply fuzz_h5 fuzz_text fuzz_pcd fuzz_json fuzz_urdf fuzz_log fuzz_config)
if(TARGET tec_bag)
  tec_fuzzer(ros2 tec_bag 512 -seed=1 -runs=20000)
  list(APPEND tec_fuzzers fuzz_ros2)
endif()
# Every harness at once (cmake --build build-fuzz --target fuzzers): ctest runs them all.
add_custom_target(fuzzers DEPENDS ${tec_fuzzers})
