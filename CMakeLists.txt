cmake_minimum_required(VERSION 3.16)
project(kinema VERSION 0.1.0 LANGUAGES C CXX)

# kinema: streaming motion-sensing engine. Layers (dependencies point down):
#   apps -> classifiers -> features -> engine ;  drivers -> engine
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Position-independent code for the host's static libraries (they may end up
# in shared objects); bare-metal firmware (cmake/arm-none-eabi.cmake) links
# at fixed addresses and would only pay for a GOT.
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KINEMA_HOST "Build the host side (drivers, apps, tests)" ON)
option(KINEMA_TESTS "Build the tests" ON)
option(KINEMA_BENCHMARKS "Build the Google Benchmark target" ON)
option(KINEMA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(KINEMA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# Core configuration (engine/config.hpp); the detector options are in apps/.
option(KINEMA_WITH_MAG "Use magnetometer readings (off: 6-axis attitude only)" ON)
option(KINEMA_WITH_ATTITUDE "Run the attitude filter (off: accelerometer-only detectors, no REST/MOTION; firmware builds)" ON)
set(KINEMA_EVENT_QUEUE_CAPACITY 64 CACHE STRING "Events the pipeline holds between two polls")

set(KINEMA_WARNINGS -Wall -Wextra -Wpedantic)
if(KINEMA_SANITIZE)
  # -fno-sanitize=vptr: the core is built with -fno-rtti, and UBSan's vptr check
  # needs the typeinfo of polymorphic core classes (Pipeline) in the tests.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(KINEMA_FUZZ)
  # Coverage instrumentation for every library the fuzz targets link (the
  # reader lives in drivers), not only the fuzz target itself.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/kinema_layer.cmake)
add_subdirectory(engine)
add_subdirectory(features)
add_subdirectory(classifiers)
if(KINEMA_HOST)
  find_package(ZLIB REQUIRED)
  add_subdirectory(drivers)
endif()
# apps/ builds only the embedded engine, its C API and the firmware without
# KINEMA_HOST (cross builds: cmake/arm-none-eabi.cmake).
add_subdirectory(apps)
if(KINEMA_HOST AND KINEMA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation: headers, static libraries and a CMake package config so that
# another project can find_package(kinema) and link kinema::engine.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(EXPORT kinemaTargets NAMESPACE kinema:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinema)
configure_package_config_file(cmake/kinemaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/kinemaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinema)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kinemaConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kinemaConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/kinemaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kinema)
