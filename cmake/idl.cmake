# Generates C++ types from every IDL file under idl/ with fastddsgen, into the build tree,
# and builds them as the library cosim_idl (SYSTEM includes, no project warnings).
# COSIM_IDL_SOURCE_DIR: where the IDL files are (default: this project's idl/; the
# standalone fuzz build in tests/fuzz sets it).
if(NOT COSIM_IDL_SOURCE_DIR)
  set(COSIM_IDL_SOURCE_DIR ${PROJECT_SOURCE_DIR}/idl)
endif()
file(GLOB COSIM_IDL_FILES CONFIGURE_DEPENDS ${COSIM_IDL_SOURCE_DIR}/*.idl)
set(COSIM_IDL_OUT ${PROJECT_BINARY_DIR}/generated/idl)
set(COSIM_IDL_SOURCES)
set(COSIM_IDL_HEADERS)
foreach(idl ${COSIM_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND COSIM_IDL_SOURCES ${COSIM_IDL_OUT}/${stem}.cxx ${COSIM_IDL_OUT}/${stem}PubSubTypes.cxx)
  list(APPEND COSIM_IDL_HEADERS ${COSIM_IDL_OUT}/${stem}.h ${COSIM_IDL_OUT}/${stem}PubSubTypes.h)
endforeach()
add_custom_command(
  OUTPUT ${COSIM_IDL_SOURCES} ${COSIM_IDL_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${COSIM_IDL_OUT}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${COSIM_IDL_OUT} -I ${COSIM_IDL_SOURCE_DIR} ${COSIM_IDL_FILES}
  DEPENDS ${COSIM_IDL_FILES}
  COMMENT "fastddsgen: generating types from idl/"
  VERBATIM)
add_library(cosim_idl STATIC ${COSIM_IDL_SOURCES})
target_include_directories(cosim_idl SYSTEM PUBLIC ${COSIM_IDL_OUT})
target_link_libraries(cosim_idl PUBLIC fastcdr fastrtps)
set_target_properties(cosim_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
