# features/: streaming detectors built on engine/ (firmware rules apply).
# One concept per file; every .cpp here is part of the library.
file(GLOB feature_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
kinema_core_library(features ${feature_sources} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_link_libraries(features PUBLIC engine)
