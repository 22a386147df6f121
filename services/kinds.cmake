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
