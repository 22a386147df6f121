find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: models, scenario, scheduling. No DDS.
file(GLOB COSIM_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(cosim_unit_tests ${COSIM_UNIT_TEST_SOURCES})
target_link_libraries(cosim_unit_tests PRIVATE cosim_core cosim_participants cosim_orchestration
  cosim_logger_ledger cosim_fit_solver GTest::gtest_main)
target_compile_options(cosim_unit_tests PRIVATE ${COSIM_WARNINGS})
target_compile_definitions(cosim_unit_tests PRIVATE
  COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A scenario test loads configs/examples/fmu_flat.yaml, whose FMUs the build exports.
add_dependencies(cosim_unit_tests cosim_fmu_vehicle cosim_fmu_motor cosim_fmu_terrain)
gtest_discover_tests(cosim_unit_tests DISCOVERY_TIMEOUT 60)

# A host destroyed while samples arrive: run here, and under AddressSanitizer by
# deploy/run-asan.sh (a build with -DCOSIM_ASAN=ON of this target only).
add_executable(cosim_host_teardown_tests teardown/host_teardown_test.cpp)
target_link_libraries(cosim_host_teardown_tests PRIVATE cosim_dds GTest::gtest_main)
target_compile_options(cosim_host_teardown_tests PRIVATE ${COSIM_WARNINGS})
target_compile_definitions(cosim_host_teardown_tests PRIVATE COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(cosim_host_teardown_tests PRIVATE ${PROJECT_SOURCE_DIR}/services)
gtest_discover_tests(cosim_host_teardown_tests DISCOVERY_TIMEOUT 60)

# The test FMUs (FMI 2.0 and 3.0), before the tests that load them; interop before the
# integration tests, which include the Cyclone DDS test when it is built.
add_subdirectory(fmus)
add_subdirectory(fmu_export)  # the project's models exported as FMUs (services/fmu/export)
add_subdirectory(interop)
add_subdirectory(integration)
add_subdirectory(bench)
