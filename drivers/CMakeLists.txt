# drivers/: host-side sample sources: recordings, the simulator, devices.
# Device drivers: one folder per chip or concept (source/ is the interface
# and the streams, iio/, i2c/, gpio/, the chips); all their .cpp files.
file(GLOB_RECURSE device_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/iio/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/i2c/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gpio/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/invensense/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpu6050/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpu9250/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/icm20948/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bmp280/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bmp388/*.cpp)
add_library(drivers STATIC
  log/labelled_log_reader.cpp
  log/labelled_log_writer.cpp
  sim/motion_simulator.cpp
  ${device_sources}
)
add_library(kinema::drivers ALIAS drivers)
target_compile_options(drivers PRIVATE ${KINEMA_WARNINGS})
target_include_directories(drivers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# libgpiod's C++ binding (v1.6, Debian 12 libgpiod-dev) for data-ready lines.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiodcxx)
target_link_libraries(drivers PUBLIC engine ZLIB::ZLIB PRIVATE PkgConfig::GPIOD)
