# libFuzzer targets; configure with CC=clang CXX=clang++ -DTEC_BUILD_FUZZERS=ON.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TEC_BUILD_FUZZERS needs clang (libFuzzer): CC=clang CXX=clang++")
endif()
set(TEC_FUZZ_SECONDS 30 CACHE STRING "How long the fuzz smoke test runs in ctest")
add_executable(fuzz_ply fuzz_ply.cpp)
target_compile_options(fuzz_ply PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_ply PRIVATE -fsanitize=fuzzer,address,undefined)
# tec_core is compiled with coverage instrumentation too, so the fuzzer sees inside the parser.
target_compile_options(tec_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_libraries(fuzz_ply PRIVATE tec_core)
enable_testing()
# Bounded memory and time: a header that lies about its counts must not make us allocate.
# libFuzzer adds what it finds to its first corpus folder: one in the build tree, so the
# source tree's seed corpus (the second) stays as committed.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-ply)
add_test(NAME fuzz.ply
         COMMAND fuzz_ply -max_total_time=${TEC_FUZZ_SECONDS} -rss_limit_mb=1024 -malloc_limit_mb=256
                 -max_len=65536 -timeout=10 -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/corpus-ply
                 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/ply)
math(EXPR TEC_FUZZ_TIMEOUT "${TEC_FUZZ_SECONDS} * 2 + 60")
set_tests_properties(fuzz.ply PROPERTIES TIMEOUT ${TEC_FUZZ_TIMEOUT})
