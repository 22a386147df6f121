# cosim-bench's smoke test: the benchmark at its smallest sizes, checking that its JSON is
# complete and sane. No speed is asserted.
add_executable(cosim_bench_tests bench_smoke_test.cpp ../integration/process.cpp
  ${PROJECT_SOURCE_DIR}/services/bench/bench_stats.cpp)
target_include_directories(cosim_bench_tests PRIVATE ${PROJECT_SOURCE_DIR}/services
  ${PROJECT_SOURCE_DIR}/tests/integration)
target_link_libraries(cosim_bench_tests PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_options(cosim_bench_tests PRIVATE ${COSIM_WARNINGS})
target_compile_definitions(cosim_bench_tests PRIVATE
  COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COSIM_BINARY="$<TARGET_FILE:cosim>"
  COSIM_BENCH_BINARY="$<TARGET_FILE:cosim-bench>")
add_dependencies(cosim_bench_tests cosim-bench)
gtest_discover_tests(cosim_bench_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS bench)
