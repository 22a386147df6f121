# Interoperability examples: EXTERNAL participants in C on Eclipse Cyclone DDS (0.10,
# Debian cyclonedds-dev + cyclonedds-tools): a terrain and a speed_controller component.
# They share nothing with the project's runtime but the IDL files: types are generated
# from idl/ by Cyclone's idlc, into this directory of the build tree (fastddsgen's output
# lives in generated/idl, apart). The run-control protocol both speak is one library,
# common/cyclone_host.c. Optional: without Cyclone DDS the project builds as before; the
# speed controller also needs cJSON (Debian libcjson-dev) for its parameters.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: cosim-cyclone-terrain and "
                 "cosim-cyclone-speed-controller (tests/interop) not built")
  return()
endif()

set(COSIM_CYCLONE_IDL
  ${PROJECT_SOURCE_DIR}/idl/terrain_state.idl
  ${PROJECT_SOURCE_DIR}/idl/vehicle_state.idl
  ${PROJECT_SOURCE_DIR}/idl/control.idl
  ${PROJECT_SOURCE_DIR}/idl/signals.idl)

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

# The run-control protocol (status, admission, START/STOP/ABORT, acknowledgements,
# timeouts, signals), shared by both programs.
add_library(cosim_cyclone_host STATIC common/cyclone_host.c)
set_target_properties(cosim_cyclone_host PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_include_directories(cosim_cyclone_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(cosim_cyclone_host PUBLIC ${COSIM_CYCLONE_TYPES} CycloneDDS::ddsc)
target_compile_options(cosim_cyclone_host PRIVATE -Wall -Wextra)

add_executable(cosim-cyclone-terrain
  cyclone_terrain/terrain.c
  cyclone_terrain/floor.c)
set_target_properties(cosim-cyclone-terrain PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_include_directories(cosim-cyclone-terrain PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_terrain)
target_link_libraries(cosim-cyclone-terrain PRIVATE cosim_cyclone_host)
target_compile_options(cosim-cyclone-terrain PRIVATE -Wall -Wextra)

# The speed_controller component: its parameters come as JSON ({params_json}), read with
# cJSON. Built only where cJSON is found too.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COSIM_CJSON QUIET IMPORTED_TARGET libcjson)
endif()
if(COSIM_CJSON_FOUND)
  set(COSIM_CJSON_LIBRARY PkgConfig::COSIM_CJSON)
else()
  find_library(COSIM_CJSON_LIB cjson)
  find_path(COSIM_CJSON_INCLUDE cjson/cJSON.h)
  if(COSIM_CJSON_LIB AND COSIM_CJSON_INCLUDE)
    add_library(cosim_cjson INTERFACE)
    target_link_libraries(cosim_cjson INTERFACE ${COSIM_CJSON_LIB})
    target_include_directories(cosim_cjson INTERFACE ${COSIM_CJSON_INCLUDE})
    set(COSIM_CJSON_LIBRARY cosim_cjson)
  endif()
endif()
if(NOT COSIM_CJSON_LIBRARY)
  message(STATUS "cJSON not found (Debian libcjson-dev): cosim-cyclone-speed-controller "
                 "(tests/interop) not built")
  return()
endif()

add_executable(cosim-cyclone-speed-controller
  cyclone_speed_controller/speed_controller.c
  cyclone_speed_controller/pi.c)
# Bit-identical to the C++ model: ISO C11 (no GNU extensions, whose default lets GCC fuse
# a * b + c into one FMA where the target has it), no contraction, no fast math.
set_target_properties(cosim-cyclone-speed-controller PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(cosim-cyclone-speed-controller PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_speed_controller)
target_link_libraries(cosim-cyclone-speed-controller PRIVATE cosim_cyclone_host
  ${COSIM_CJSON_LIBRARY} m)
target_compile_options(cosim-cyclone-speed-controller PRIVATE -Wall -Wextra -ffp-contract=off)
