# drivers/: host-side sample sources: recordings, the simulator, devices.
add_library(drivers STATIC
  log/labelled_log_reader.cpp
  log/labelled_log_writer.cpp
  sim/motion_simulator.cpp
)
add_library(kinema::drivers ALIAS drivers)
target_compile_options(drivers PRIVATE ${KINEMA_WARNINGS})
target_include_directories(drivers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(drivers PUBLIC engine ZLIB::ZLIB)
