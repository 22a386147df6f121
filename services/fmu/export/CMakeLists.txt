# The project's models as FMI 2.0 co-simulation FMUs, part of the default build:
# ${CMAKE_BINARY_DIR}/fmus/{motor,vehicle,terrain,battery}.fmu (model identifiers
# cosim_<kind>). Each FMU's binary is the one FMI 2.0 adapter (fmi2_slave.cpp) over the
# model's table (<kind>_export.cpp) and the model's own sources, compiled into it (no DDS,
# no other library of the project). Its modelDescription.xml and GUID header are
# generated at build time by cosim-fmu-description from the kind's registration.

# The generator: the four tables, the kinds (their ports) and the scenario loader.
add_executable(cosim-fmu-description
  generate_model_description.cpp model_description.cpp exported_model.cpp
  motor_export.cpp vehicle_export.cpp terrain_export.cpp battery_export.cpp)
target_link_libraries(cosim-fmu-description PRIVATE cosim_kinds cosim_core)
target_compile_options(cosim-fmu-description PRIVATE ${COSIM_WARNINGS})

# cosim_export_fmu(<kind> <model sources...>): ${CMAKE_BINARY_DIR}/fmus/<kind>.fmu, target
# cosim_fmu_<kind> (its binary cosim_fmu_<kind>_binary, in cosim_fmu_<kind>.stage/).
function(cosim_export_fmu kind)
  set(id cosim_${kind})
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/${kind})
  set(xml ${generated}/modelDescription.xml)
  set(guid ${generated}/fmu_guid.h)
  add_custom_command(
    OUTPUT ${xml} ${guid}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${generated}
    COMMAND cosim-fmu-description ${id} ${xml} ${guid}
    DEPENDS cosim-fmu-description
    COMMENT "Generating the model description of ${id}"
    VERBATIM)
  set(models)
  foreach(model ${ARGN})
    list(APPEND models ${PROJECT_SOURCE_DIR}/services/${model})
  endforeach()
  set(archive ${CMAKE_BINARY_DIR}/fmus/${kind}.fmu)
  cosim_add_fmu(TARGET cosim_fmu_${kind} MODEL_IDENTIFIER ${id} FMI_VERSION 2
                MODEL_DESCRIPTION ${xml} OUTPUT ${archive}
                SOURCES fmi2_slave.cpp exported_model.cpp ${kind}_export.cpp ${guid} ${models}
                LINK Eigen3::Eigen)
  # Where the test finds the generated description and the archive (tests/fmu_export).
  set_target_properties(cosim_fmu_${kind} PROPERTIES
    COSIM_MODEL_DESCRIPTION ${xml} COSIM_ARCHIVE ${archive})
  target_include_directories(cosim_fmu_${kind}_binary PRIVATE ${generated}
    ${PROJECT_SOURCE_DIR}/services ${PROJECT_SOURCE_DIR}/common/include)
  target_compile_definitions(cosim_fmu_${kind}_binary PRIVATE
    COSIM_FMU_DEFINITION=cosim::fmu_export::${kind}_definition)
  target_compile_options(cosim_fmu_${kind}_binary PRIVATE ${COSIM_WARNINGS})
  # Everything the binary uses is resolved when it is linked, not first at dlopen (only
  # the fmi2 functions are visible: cosim_add_fmu builds with hidden visibility).
  target_link_options(cosim_fmu_${kind}_binary PRIVATE -Wl,--no-undefined)
endfunction()

cosim_export_fmu(motor motor/motor_model.cpp)
cosim_export_fmu(vehicle vehicle/vehicle_model.cpp motor/motor_model.cpp)
cosim_export_fmu(terrain terrain/terrain_model.cpp)
cosim_export_fmu(battery battery/battery_model.cpp)
