# The registered component kinds' sources, found by name: each kind's folder holds
# <kind>_kind.cpp (its ports, parameters and adapter) and <kind>_model.cpp (its model). A
# new kind adds its folder and one line in kinds.cpp; nothing here. Included by this
# folder's CMakeLists.txt and by tests/fuzz/CMakeLists.txt.
file(GLOB COSIM_KIND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*/*_kind.cpp)
list(SORT COSIM_KIND_SOURCES)
set(COSIM_KIND_MODEL_SOURCES)
foreach(kind ${COSIM_KIND_SOURCES})
  string(REGEX REPLACE "_kind\\.cpp$" "_model.cpp" model ${kind})
  if(EXISTS ${model})
    list(APPEND COSIM_KIND_MODEL_SOURCES ${model})
  endif()
endforeach()

# A kind that needs more than its two files (libraries, helper sources, a program of its
# own) says so in services/<kind>/kind.cmake, which may append to COSIM_KIND_SOURCES,
# COSIM_KIND_MODEL_SOURCES and COSIM_KIND_LIBRARIES (linked by the models' library).
set(COSIM_KIND_LIBRARIES)
file(GLOB COSIM_KIND_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*/kind.cmake)
list(SORT COSIM_KIND_FRAGMENTS)
foreach(fragment ${COSIM_KIND_FRAGMENTS})
  include(${fragment})
endforeach()
