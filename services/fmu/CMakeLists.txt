# The fmu kind (FMI 2.0 and 3.0 co-simulation import) is built with the other kinds
# (kinds.cmake); here: its own program and the project's models exported as FMUs.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/export/CMakeLists.txt)
  add_subdirectory(export)
endif()

# cosim-fmu: plays one fmu component, as cosim-component plays the other kinds.
cosim_service(fmu main.cpp)
# Beside the other services, where the launcher looks for it.
set_target_properties(cosim-fmu PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/services)
