# apps/: what uses every layer below.
#   embedded/  the whole engine as one object and its C API (core rules: it
#              goes into firmware)
#   firmware/  Cortex-M4F images (QEMU replay, size probe) and their host twins
#   kinema/    the kinema CLI; JSON is written only here (host only)

# Compile-time configuration: what a product leaves out (see
# apps/embedded/motion_engine.hpp, "build configuration"). Each option becomes
# the macro of the same name, 1 or 0, for everything that links `embedded`.
option(KINEMA_WITH_STEPS "Compile the step detector into MotionEngine" ON)
option(KINEMA_WITH_GESTURES "Compile the gesture detector into MotionEngine" ON)
option(KINEMA_WITH_VERTICAL "Compile the vertical-motion / floor detector into MotionEngine" ON)
option(KINEMA_WITH_ACTIVITY "Compile the activity classifier (and its model) into MotionEngine" ON)
option(KINEMA_WITH_MAG "Use magnetometer readings (off: 6-axis attitude only)" ON)
option(KINEMA_WITH_BARO "Take barometer samples (off: no barometric code linked)" ON)
set(KINEMA_CONFIG_OPTIONS STEPS GESTURES VERTICAL ACTIVITY MAG BARO)
# KINEMA_WITH_ATTITUDE (root CMakeLists, a core option) OFF leaves the frames
# unfused: only the step detector has an accelerometer-only path, and the
# host tools report the attitude.
if(NOT KINEMA_WITH_ATTITUDE)
  foreach(opt GESTURES VERTICAL ACTIVITY)
    if(KINEMA_WITH_${opt})
      message(FATAL_ERROR "KINEMA_WITH_${opt} needs KINEMA_WITH_ATTITUDE (the fused attitude)")
    endif()
  endforeach()
  if(KINEMA_HOST)
    message(FATAL_ERROR "KINEMA_WITH_ATTITUDE=OFF is a firmware configuration: set KINEMA_HOST=OFF")
  endif()
endif()

file(GLOB embedded_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embedded/*.cpp)
kinema_core_library(embedded ${embedded_sources})
target_link_libraries(embedded PUBLIC classifiers features engine)
foreach(opt ${KINEMA_CONFIG_OPTIONS})
  if(KINEMA_WITH_${opt})
    target_compile_definitions(embedded PUBLIC KINEMA_WITH_${opt}=1)
  else()
    target_compile_definitions(embedded PUBLIC KINEMA_WITH_${opt}=0)
  endif()
endforeach()

if(KINEMA_HOST)
  file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinema/*.cpp)
  list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/kinema/main.cpp)
  add_library(kinema_app STATIC ${cli_sources})
  target_compile_options(kinema_app PRIVATE ${KINEMA_WARNINGS})
  target_include_directories(kinema_app PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(kinema_app PUBLIC KINEMA_VERSION="${PROJECT_VERSION}")
  target_link_libraries(kinema_app PUBLIC embedded drivers activity_training classifiers features engine)
  # The pedometer's --plot (apps/kinema/step_plot.cpp) draws with OpenCV.
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  target_include_directories(kinema_app SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(kinema_app PRIVATE ${OpenCV_LIBS})

  add_executable(kinema kinema/main.cpp)
  target_compile_options(kinema PRIVATE ${KINEMA_WARNINGS})
  target_link_libraries(kinema PRIVATE kinema_app)
  install(TARGETS kinema RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

add_subdirectory(firmware)
