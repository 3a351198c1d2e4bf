# classifiers/: activity inference in the core (firmware rules apply); the
# host-side training lives in classifiers/training/ (OpenCV).
file(GLOB classifier_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
kinema_core_library(classifiers ${classifier_sources} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_link_libraries(classifiers PUBLIC features engine)
if(KINEMA_HOST)
  add_subdirectory(training)
endif()
