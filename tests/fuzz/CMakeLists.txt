# Coverage-guided fuzzing with libFuzzer. A standalone project (not part of the normal g++
# build): it needs clang and builds the project sources it fuzzes itself, instrumented.
#
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#   cmake --build build-fuzz
#
# Targets: scenario_fuzzer (common/src/scenario.cpp), sample_fuzzer (fastddsgen types'
# CDR deserialization, ParticipantHost::validate_step_sample, InputPort). deploy/run-fuzz.sh
# builds and runs both; tests/fuzz/README.md says more.
cmake_minimum_required(VERSION 3.22)
project(cosim_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzers need clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  # Optimised enough to be fast, with frames and lines for readable sanitizer stacks.
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(COSIM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Every object gets coverage instrumentation and ASan/UBSan. UBSan stays recoverable at
# compile time, but each fuzzer sets halt_on_error=1 by default (__ubsan_default_options),
# so any UB report is fatal and libFuzzer records it as a crash, while a known issue can
# still be set aside with UBSAN_OPTIONS=suppressions=FILE (tests/fuzz/README.md).
# The fuzzer executables link libFuzzer's main.
set(COSIM_FUZZ_SANITIZERS address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${COSIM_FUZZ_SANITIZERS}
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=${COSIM_FUZZ_SANITIZERS})
set(COSIM_FUZZ_WARNINGS -Wall -Wextra)

# Types from idl/, generated into this build tree by the main build's own rule
# (cmake/idl.cmake), compiled instrumented; generated code gets no warnings.
set(COSIM_IDL_SOURCE_DIR ${COSIM_ROOT}/idl)
include(${COSIM_ROOT}/cmake/idl.cmake)
target_compile_options(cosim_idl PRIVATE -w)

# The project sources under test, compiled here with the sanitizers; the kinds as the main
# build finds them.
include(${COSIM_ROOT}/services/kinds.cmake)
# The loader with what it calls: the structure's checks and the registered kinds (their
# parameter parsing and models).
add_library(cosim_fuzz_scenario STATIC
  ${COSIM_ROOT}/common/src/scenario.cpp
  ${COSIM_ROOT}/common/src/scenario_error.cpp
  ${COSIM_ROOT}/common/src/system.cpp
  ${COSIM_ROOT}/common/src/components.cpp
  ${COSIM_ROOT}/services/kinds.cpp
  ${COSIM_KIND_SOURCES}
  ${COSIM_KIND_MODEL_SOURCES})
target_include_directories(cosim_fuzz_scenario PUBLIC ${COSIM_ROOT}/common/include
                                                      ${COSIM_ROOT}/services)
target_link_libraries(cosim_fuzz_scenario PUBLIC yaml-cpp Eigen3::Eigen ${COSIM_KIND_LIBRARIES})
target_compile_options(cosim_fuzz_scenario PRIVATE ${COSIM_FUZZ_WARNINGS})

add_library(cosim_fuzz_lockstep STATIC ${COSIM_ROOT}/common/src/lockstep.cpp)
target_include_directories(cosim_fuzz_lockstep PUBLIC ${COSIM_ROOT}/common/include
                                                      ${COSIM_ROOT}/services)
target_link_libraries(cosim_fuzz_lockstep PUBLIC cosim_idl)
target_compile_options(cosim_fuzz_lockstep PRIVATE ${COSIM_FUZZ_WARNINGS})

add_executable(scenario_fuzzer scenario_fuzzer.cpp)
target_link_libraries(scenario_fuzzer PRIVATE cosim_fuzz_scenario)
target_compile_options(scenario_fuzzer PRIVATE ${COSIM_FUZZ_WARNINGS})
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)

# host.hpp (validate_step_sample is a header template) includes scenario.hpp and dds.hpp;
# nothing of host.cpp or dds.cpp is linked, so no DDS participant is ever created.
add_executable(sample_fuzzer sample_fuzzer.cpp)
target_link_libraries(sample_fuzzer PRIVATE cosim_fuzz_lockstep cosim_idl fastcdr fastrtps)
target_compile_options(sample_fuzzer PRIVATE ${COSIM_FUZZ_WARNINGS})
target_link_options(sample_fuzzer PRIVATE -fsanitize=fuzzer)
