# apps/: what uses every layer below.
#   embedded/  the whole engine as one object (core rules: it goes into firmware)
#   kinema/    the kinema CLI; JSON is written only here

file(GLOB embedded_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embedded/*.cpp)
kinema_core_library(embedded ${embedded_sources})
target_link_libraries(embedded PUBLIC classifiers features engine)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinema/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/kinema/main.cpp)
add_library(kinema_app STATIC ${cli_sources})
target_compile_options(kinema_app PRIVATE ${KINEMA_WARNINGS})
target_include_directories(kinema_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(kinema_app PUBLIC KINEMA_VERSION="${PROJECT_VERSION}")
target_link_libraries(kinema_app PUBLIC embedded drivers classifiers features engine)

add_executable(kinema kinema/main.cpp)
target_compile_options(kinema PRIVATE ${KINEMA_WARNINGS})
target_link_libraries(kinema PRIVATE kinema_app)
install(TARGETS kinema RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
