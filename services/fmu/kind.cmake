# The fmu kind: FMI 2.0 and 3.0 co-simulation FMUs as components. Its loader (unpacking
# with libzip, modelDescription.xml with tinyxml2, the binary with dlopen) is plain C++
# without DDS, built with the models.
# libzip through pkg-config: Debian's CMake package of it also wants its command-line tools.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)
find_package(tinyxml2 REQUIRED)
list(APPEND COSIM_KIND_MODEL_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/fmu_archive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fmu_description.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fmu_instance.cpp)
find_package(spdlog REQUIRED)
list(APPEND COSIM_KIND_LIBRARIES PkgConfig::LIBZIP tinyxml2::tinyxml2 spdlog::spdlog ${CMAKE_DL_LIBS})
