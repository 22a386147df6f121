# Integration tests: the real cosim binary and its service processes over DDS (loopback /
# shared memory). Every test uses its own DDS domain, so `ctest -j` stays correct.
add_executable(cosim_integration_tests
  run_test.cpp
  baseline_test.cpp
  components_test.cpp
  backpressure_test.cpp
  batched_test.cpp
  replay_test.cpp
  inspect_test.cpp
  external_test.cpp
  hang_test.cpp
  crash_test.cpp
  bad_sample_test.cpp
  plot_report_test.cpp
  qos_test.cpp
  network_test.cpp
  netns.cpp
  live_test.cpp
  soak_test.cpp
  security_test.cpp
  fit_test.cpp
  fmu_test.cpp
  sweep_test.cpp
  hostile_test.cpp
  isolation_test.cpp
  storage_test.cpp
  thread_id_test.cpp
  process.cpp
  status_report.cpp
)
target_link_libraries(cosim_integration_tests PRIVATE cosim_participants cosim_dds SQLite::SQLite3
  GTest::gtest_main)
target_compile_options(cosim_integration_tests PRIVATE ${COSIM_WARNINGS})
target_include_directories(cosim_integration_tests PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_compile_definitions(cosim_integration_tests PRIVATE
  COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COSIM_BINARY="$<TARGET_FILE:cosim>"
  COSIM_TEST_FMU_DIR="${COSIM_TEST_FMU_DIR}"
  COSIM_EXPORTED_FMU_DIR="${PROJECT_BINARY_DIR}/fmus")
# The terrain written in C against Cyclone DDS (tests/interop), where Cyclone is installed;
# deploy/setup.sh installs it, so CI always runs this.
if(TARGET cosim-cyclone-terrain)
  target_sources(cosim_integration_tests PRIVATE interop_test.cpp)
  target_compile_definitions(cosim_integration_tests PRIVATE
    COSIM_CYCLONE_TERRAIN="$<TARGET_FILE:cosim-cyclone-terrain>")
  add_dependencies(cosim_integration_tests cosim-cyclone-terrain)
  # The speed_controller component in C (needs cJSON too): its tests in interop_test.cpp.
  if(TARGET cosim-cyclone-speed-controller)
    target_compile_definitions(cosim_integration_tests PRIVATE
      COSIM_CYCLONE_SPEED_CONTROLLER="$<TARGET_FILE:cosim-cyclone-speed-controller>")
    add_dependencies(cosim_integration_tests cosim-cyclone-speed-controller)
  endif()
endif()
add_dependencies(cosim_integration_tests cosim cosim-orchestrator cosim-logger cosim-motor cosim-component
  cosim-terrain cosim-vehicle cosim-fmu cosim_test_fmus
  cosim_fmu_motor cosim_fmu_vehicle cosim_fmu_terrain)
gtest_discover_tests(cosim_integration_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "-Isolation.FourRuns*"
  PROPERTIES TIMEOUT 120 LABELS integration)
# Four runs at once on one domain (some 20 participants) on top of a parallel ctest on 2
# cores: alone, so that what it shows is the runs' isolation, not the machine's load.
gtest_discover_tests(cosim_integration_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "Isolation.FourRuns*"
  PROPERTIES TIMEOUT 120 LABELS integration RUN_SERIAL TRUE)
