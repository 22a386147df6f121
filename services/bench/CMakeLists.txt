# cosim-bench (README "Performance", deploy/run-bench.sh) and the participant it starts,
# cosim-bench-node; both go beside `cosim`, where cosim-bench finds them.
add_library(cosim_bench_federation STATIC federation_participants.cpp)
target_include_directories(cosim_bench_federation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cosim_bench_federation PUBLIC cosim_core)
target_compile_options(cosim_bench_federation PRIVATE ${COSIM_WARNINGS})

add_executable(cosim-bench-node node_main.cpp)
target_link_libraries(cosim-bench-node PRIVATE cosim_bench_federation cosim_dds)
target_compile_options(cosim-bench-node PRIVATE ${COSIM_WARNINGS})

add_executable(cosim-bench bench_main.cpp bench_measures.cpp bench_process.cpp bench_report.cpp
  bench_stats.cpp)
target_link_libraries(cosim-bench PRIVATE cosim_bench_federation cosim_dds)
target_compile_options(cosim-bench PRIVATE ${COSIM_WARNINGS})
target_compile_definitions(cosim-bench PRIVATE COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cosim-bench cosim cosim-bench-node cosim-orchestrator cosim-logger cosim-motor
  cosim-terrain cosim-vehicle)
set_target_properties(cosim-bench cosim-bench-node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/services)
