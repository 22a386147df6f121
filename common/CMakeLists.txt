# cosim_core: everything that knows nothing of DDS (time, scenario, logging, recording,
# results); cosim_dds: the one wrapper around Fast DDS and the lockstep host built on it.
add_library(cosim_core STATIC
  src/scenario.cpp
  src/scenario_error.cpp
  src/system.cpp
  src/components.cpp
  src/component_participant.cpp
  src/logging.cpp
  src/recorder.cpp
  src/summary.cpp
  src/recording.cpp
  src/lockstep.cpp
  src/topics.cpp
  src/step_times.cpp
  src/topology.cpp
)
target_include_directories(cosim_core PUBLIC include ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(cosim_core PUBLIC cosim_idl Eigen3::Eigen spdlog::spdlog yaml-cpp
  nlohmann_json::nlohmann_json SQLite::SQLite3 Threads::Threads)
target_compile_options(cosim_core PRIVATE ${COSIM_WARNINGS})
# The scenario loader finds component kinds through the registry that services/kinds.cpp
# fills (register_builtin_kinds): the two static libraries refer to each other.
target_link_libraries(cosim_core PUBLIC cosim_kinds)

add_library(cosim_dds STATIC
  src/dds.cpp
  src/host.cpp
  src/service_main.cpp
  src/discovery.cpp
  src/security.cpp
  src/network.cpp
  src/thread_id.cpp
)
target_link_libraries(cosim_dds PUBLIC cosim_core fastrtps fastcdr CLI11::CLI11)
target_link_libraries(cosim_dds PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2)
target_compile_options(cosim_dds PRIVATE ${COSIM_WARNINGS})
