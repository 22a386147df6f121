find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: models, scenario, scheduling. No DDS.
add_executable(cosim_unit_tests
  unit/motor_test.cpp
  unit/vehicle_test.cpp
  unit/terrain_test.cpp
  unit/scenario_test.cpp
  unit/lockstep_test.cpp
  unit/summary_test.cpp
)
target_link_libraries(cosim_unit_tests PRIVATE cosim_core GTest::gtest_main)
target_compile_options(cosim_unit_tests PRIVATE ${COSIM_WARNINGS})
target_compile_definitions(cosim_unit_tests PRIVATE
  COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cosim_unit_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(integration)
