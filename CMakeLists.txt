cmake_minimum_required(VERSION 3.22)
project(cosim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS-Security checks (Fast DDS uses it too)
find_package(tinyxml2 REQUIRED)  # governance and permissions documents
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Warnings for the project's own code only; generated code is built apart.
set(COSIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# -DCOSIM_ASAN=ON: everything built with AddressSanitizer (deploy/run-asan.sh).
option(COSIM_ASAN "Build with AddressSanitizer" OFF)
if(COSIM_ASAN)
  add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

include(cmake/idl.cmake)
include(cmake/fmu.cmake)
add_subdirectory(common)
add_subdirectory(services)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
