# The exported FMUs (services/fmu/export) against the builtin models, bit for bit: their
# binaries driven with the importer's timing, their model descriptions, their archives.
add_executable(cosim_fmu_export_tests fmu_export_test.cpp)
target_link_libraries(cosim_fmu_export_tests PRIVATE cosim_participants cosim_core
  tinyxml2::tinyxml2 ${CMAKE_DL_LIBS} GTest::gtest_main)
target_compile_options(cosim_fmu_export_tests PRIVATE ${COSIM_WARNINGS})
set(fmu_export_paths)
foreach(kind motor vehicle terrain battery)
  string(TOUPPER ${kind} KIND)
  list(APPEND fmu_export_paths
    COSIM_FMU_${KIND}_BINARY="$<TARGET_FILE:cosim_fmu_${kind}_binary>"
    COSIM_FMU_${KIND}_DESCRIPTION="$<TARGET_PROPERTY:cosim_fmu_${kind},COSIM_MODEL_DESCRIPTION>"
    COSIM_FMU_${KIND}_ARCHIVE="$<TARGET_PROPERTY:cosim_fmu_${kind},COSIM_ARCHIVE>")
  add_dependencies(cosim_fmu_export_tests cosim_fmu_${kind})
endforeach()
target_compile_definitions(cosim_fmu_export_tests PRIVATE ${fmu_export_paths}
  COSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COSIM_FMU_DESCRIPTION_TOOL="$<TARGET_FILE:cosim-fmu-description>")
gtest_discover_tests(cosim_fmu_export_tests DISCOVERY_TIMEOUT 60)
target_include_directories(cosim_fmu_export_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
