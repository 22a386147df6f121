# Interoperability example: an EXTERNAL terrain participant in C on Eclipse Cyclone DDS
# (0.10, Debian cyclonedds-dev + cyclonedds-tools). It shares nothing with the project's
# runtime but the IDL files: types are generated from idl/ by Cyclone's idlc, into this
# directory of the build tree (fastddsgen's output lives in generated/idl, apart).
# Optional: without Cyclone DDS the project builds as before.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: cosim-cyclone-terrain (tests/interop) not built")
  return()
endif()

set(COSIM_CYCLONE_IDL
  ${PROJECT_SOURCE_DIR}/idl/terrain_state.idl
  ${PROJECT_SOURCE_DIR}/idl/vehicle_state.idl
  ${PROJECT_SOURCE_DIR}/idl/control.idl)

if(COMMAND idlc_generate)
  # Every struct is @final in the IDL already; DEFAULT_EXTENSIBILITY final keeps XCDR1 even
  # if an annotation is forgotten (Fast DDS 2.9 cannot read XCDR2). Output: this binary dir.
  idlc_generate(TARGET cosim_cyclone_types FILES ${COSIM_CYCLONE_IDL}
                DEFAULT_EXTENSIBILITY final)
  set(COSIM_CYCLONE_TYPES cosim_cyclone_types)
else()
  find_program(COSIM_IDLC idlc REQUIRED)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/cyclone_idl)
  set(generated)
  foreach(idl ${COSIM_CYCLONE_IDL})
    get_filename_component(stem ${idl} NAME_WE)
    add_custom_command(
      OUTPUT ${out}/${stem}.c ${out}/${stem}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
      COMMAND ${COSIM_IDLC} -x final -o ${out} ${idl}
      DEPENDS ${idl}
      COMMENT "idlc: generating C types from ${stem}.idl"
      VERBATIM)
    list(APPEND generated ${out}/${stem}.c)
  endforeach()
  add_library(cosim_cyclone_types INTERFACE)
  target_sources(cosim_cyclone_types INTERFACE ${generated})
  target_include_directories(cosim_cyclone_types INTERFACE ${out})
  set(COSIM_CYCLONE_TYPES cosim_cyclone_types)
endif()

add_executable(cosim-cyclone-terrain
  cyclone_terrain/terrain.c
  cyclone_terrain/floor.c)
set_target_properties(cosim-cyclone-terrain PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_include_directories(cosim-cyclone-terrain PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_terrain)
target_link_libraries(cosim-cyclone-terrain PRIVATE ${COSIM_CYCLONE_TYPES} CycloneDDS::ddsc)
target_compile_options(cosim-cyclone-terrain PRIVATE -Wall -Wextra)
