# libFuzzer targets. Needs clang (-fsanitize=fuzzer); run with
# scripts/run_fuzz.sh, which configures its own build-fuzz directory.
#
# The target compiles the reader and writer sources itself instead of linking
# poise_core, so that only the code under test carries the fuzzer's coverage
# instrumentation and sanitizers, and so that it builds on its own.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "POISE_WITH_FUZZ needs clang++ (libFuzzer), got "
                      "${CMAKE_CXX_COMPILER_ID}: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (see scripts/run_fuzz.sh)")
endif()

set(POISE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined
                     -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

add_executable(bvh_fuzz
  bvh_fuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../src/io/bvh_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../src/io/bvh_writer.cpp
)
target_include_directories(bvh_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(bvh_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(bvh_fuzz PRIVATE ${POISE_FUZZ_FLAGS} -Wall -Wextra)
target_link_options(bvh_fuzz PRIVATE ${POISE_FUZZ_FLAGS})
