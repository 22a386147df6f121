# The test FMUs the FMU importer's tests load, each at ${COSIM_TEST_FMU_DIR}/<Name>.fmu, and the
# broken packages of its load checks. Tests that load them: add_dependencies(<test>
# cosim_test_fmus). Each FMU's shared library is also in its staging tree,
# ${COSIM_TEST_FMU_DIR}/test_fmu_<Name>.stage/binaries/<platform>/<Name>.so.
set(COSIM_TEST_FMU_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(COSIM_TEST_FMU_DIR ${COSIM_TEST_FMU_DIR} PARENT_SCOPE)

# test_fmu(<Name> <version> <sources...>): <Name>.fmu from <Name>.xml, in C11 with the
# project's warnings.
function(test_fmu name version)
  cosim_add_fmu(TARGET test_fmu_${name} MODEL_IDENTIFIER ${name} FMI_VERSION ${version}
                MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/${name}.xml
                OUTPUT ${COSIM_TEST_FMU_DIR}/${name}.fmu
                SOURCES ${ARGN} LINK m)
  set_target_properties(test_fmu_${name}_binary PROPERTIES
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(test_fmu_${name}_binary PRIVATE ${COSIM_WARNINGS})
  # Every FMI function defined: an undefined symbol would fail dlopen, fail the link instead.
  target_link_options(test_fmu_${name}_binary PRIVATE -Wl,--no-undefined)
endfunction()

# The FMI 2.0 ones share the frame (fmi2_frame.h).
test_fmu(FirstOrderLag 2 fmi2_frame.c first_order_lag.c)
test_fmu(Gain 2 fmi2_frame.c gain.c)
test_fmu(FailAt 2 fmi2_frame.c fail_at.c)
test_fmu(CrashAt 2 fmi2_frame.c crash_at.c)
test_fmu(StringInput 2 fmi2_frame.c string_input.c)
test_fmu(FirstOrderLag3 3 first_order_lag3.c)
set(test_fmu_targets test_fmu_FirstOrderLag test_fmu_Gain test_fmu_FailAt test_fmu_CrashAt
    test_fmu_StringInput test_fmu_FirstOrderLag3)

# The broken packages. test_fmu_package(<Name> [MODEL_DESCRIPTION <xml>] [BINARY]): a zip
# <Name>.fmu of modelDescription.xml (when given) and of FirstOrderLag's shared library as
# binaries/linux64/FirstOrderLag.so (with BINARY), staged in test_fmu_<Name>.stage.
function(test_fmu_package name)
  cmake_parse_arguments(PACKAGE "BINARY" "MODEL_DESCRIPTION" "" ${ARGN})
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/test_fmu_${name}.stage)
  set(output ${COSIM_TEST_FMU_DIR}/${name}.fmu)
  set(commands)
  set(entries)
  set(depends)
  if(PACKAGE_MODEL_DESCRIPTION)
    list(APPEND commands COMMAND ${CMAKE_COMMAND} -E copy ${PACKAGE_MODEL_DESCRIPTION}
                                 ${stage}/modelDescription.xml)
    list(APPEND entries modelDescription.xml)
    list(APPEND depends ${PACKAGE_MODEL_DESCRIPTION})
  endif()
  if(PACKAGE_BINARY)
    list(APPEND commands
         COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/linux64
         COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:test_fmu_FirstOrderLag_binary>
                 ${stage}/binaries/linux64/FirstOrderLag.so)
    list(APPEND entries binaries)
    list(APPEND depends test_fmu_FirstOrderLag_binary)
  endif()
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage} ${output}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}
    ${commands}
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage}
            ${CMAKE_COMMAND} -E tar cf ${output} --format=zip ${entries}
    DEPENDS ${depends}
    COMMENT "Packaging ${output}"
    VERBATIM)
  add_custom_target(test_fmu_${name} ALL DEPENDS ${output})
endfunction()

test_fmu_package(NoModelDescription BINARY)
test_fmu_package(NoBinary MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/FirstOrderLag.xml)
test_fmu_package(NoCoSimulation BINARY
                 MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/NoCoSimulation.xml)
test_fmu_package(Fmi1 BINARY MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/Fmi1.xml)
list(APPEND test_fmu_targets test_fmu_NoModelDescription test_fmu_NoBinary
     test_fmu_NoCoSimulation test_fmu_Fmi1)

# NotAZip.fmu: a text file.
add_custom_command(
  OUTPUT ${COSIM_TEST_FMU_DIR}/NotAZip.fmu
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/NotAZip.txt
          ${COSIM_TEST_FMU_DIR}/NotAZip.fmu
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/NotAZip.txt
  COMMENT "Writing ${COSIM_TEST_FMU_DIR}/NotAZip.fmu"
  VERBATIM)
add_custom_target(test_fmu_NotAZip ALL DEPENDS ${COSIM_TEST_FMU_DIR}/NotAZip.fmu)
list(APPEND test_fmu_targets test_fmu_NotAZip)

add_custom_target(cosim_test_fmus)
add_dependencies(cosim_test_fmus ${test_fmu_targets})

# The FMUs' own check: each shared library loaded from its staging tree and driven as the
# importer drives it.
add_executable(cosim_test_fmus_check check_fmus.cpp)
target_include_directories(cosim_test_fmus_check PRIVATE ${PROJECT_SOURCE_DIR}/services/fmu)
target_link_libraries(cosim_test_fmus_check PRIVATE GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_options(cosim_test_fmus_check PRIVATE ${COSIM_WARNINGS})
target_compile_definitions(cosim_test_fmus_check PRIVATE
  COSIM_TEST_FMU_DIR="${COSIM_TEST_FMU_DIR}"
  FIRST_ORDER_LAG_SO="$<TARGET_FILE:test_fmu_FirstOrderLag_binary>"
  FIRST_ORDER_LAG3_SO="$<TARGET_FILE:test_fmu_FirstOrderLag3_binary>"
  GAIN_SO="$<TARGET_FILE:test_fmu_Gain_binary>"
  FAIL_AT_SO="$<TARGET_FILE:test_fmu_FailAt_binary>"
  CRASH_AT_SO="$<TARGET_FILE:test_fmu_CrashAt_binary>"
  STRING_INPUT_SO="$<TARGET_FILE:test_fmu_StringInput_binary>")
add_dependencies(cosim_test_fmus_check cosim_test_fmus)
# Prefixed: the importer's tests may have suites named after the FMUs too.
gtest_discover_tests(cosim_test_fmus_check TEST_PREFIX "test_fmus." DISCOVERY_TIMEOUT 60)
