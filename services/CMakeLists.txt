# Each service folder holds its model (plain C++, no DDS), its config, its lockstep
# participant (the model behind ports) and its main.
include(kinds.cmake)
add_library(cosim_models STATIC ${COSIM_KIND_MODEL_SOURCES})
target_include_directories(cosim_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/common/include)
target_link_libraries(cosim_models PUBLIC Eigen3::Eigen ${COSIM_KIND_LIBRARIES})
target_compile_options(cosim_models PRIVATE ${COSIM_WARNINGS})

# The component kinds of the registry (cosim/components.hpp): each in its own folder
# (kinds.cmake finds them), all registered in kinds.cpp.
add_library(cosim_kinds STATIC kinds.cpp ${COSIM_KIND_SOURCES})
target_link_libraries(cosim_kinds PUBLIC cosim_models cosim_core)
target_compile_options(cosim_kinds PRIVATE ${COSIM_WARNINGS})

add_library(cosim_participants STATIC
  motor/motor_participant.cpp
  vehicle/vehicle_participant.cpp
  terrain/terrain_participant.cpp
)
target_link_libraries(cosim_participants PUBLIC cosim_models cosim_core)
target_compile_options(cosim_participants PRIVATE ${COSIM_WARNINGS})

# The orchestrator's judgement (who is expected, status reports, matching, hang
# diagnosis), apart from its DDS endpoints, so that unit tests reach it.
add_library(cosim_orchestration STATIC orchestrator/supervision.cpp)
target_link_libraries(cosim_orchestration PUBLIC cosim_core)
target_compile_options(cosim_orchestration PRIVATE ${COSIM_WARNINGS})

# The logger's bookkeeping (which steps each topic holds, how a sample is taken).
add_library(cosim_logger_ledger STATIC logger/ledger.cpp)
target_link_libraries(cosim_logger_ledger PUBLIC cosim_core)
target_compile_options(cosim_logger_ledger PRIVATE ${COSIM_WARNINGS})

function(cosim_service name)
  add_executable(cosim-${name} ${ARGN})
  target_link_libraries(cosim-${name} PRIVATE cosim_participants cosim_dds)
  target_compile_options(cosim-${name} PRIVATE ${COSIM_WARNINGS})
endfunction()

cosim_service(motor motor/main.cpp)
cosim_service(vehicle vehicle/main.cpp)
cosim_service(terrain terrain/main.cpp)
cosim_service(logger logger/main.cpp)
target_link_libraries(cosim-logger PRIVATE cosim_logger_ledger)
cosim_service(orchestrator orchestrator/main.cpp)
target_link_libraries(cosim-orchestrator PRIVATE cosim_orchestration)
cosim_service(component component/main.cpp)

# `cosim fit`'s Levenberg–Marquardt and statistics (on Eigen) and its parameter paths in a
# scenario file, apart from the runs, so that unit tests reach them.
add_library(cosim_fit_solver STATIC cosim/fit_solver.cpp cosim/fit_paths.cpp)
target_include_directories(cosim_fit_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosim_fit_solver PUBLIC Eigen3::Eigen cosim_core)
target_compile_options(cosim_fit_solver PRIVATE ${COSIM_WARNINGS})

add_executable(cosim cosim/main.cpp cosim/launcher.cpp cosim/in_process.cpp cosim/results.cpp
  cosim/inspect.cpp cosim/progress.cpp cosim/plot.cpp cosim/report.cpp cosim/live.cpp
  cosim/fit.cpp cosim/check.cpp cosim/sweep.cpp cosim/spawn.cpp)
target_include_directories(cosim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosim PRIVATE cosim_participants cosim_dds cosim_fit_solver)
target_compile_options(cosim PRIVATE ${COSIM_WARNINGS})
add_subdirectory(bench)
add_subdirectory(fmu)
