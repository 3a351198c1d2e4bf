# apps/: the kinema CLI. Uses every layer below; JSON is written only here.
add_library(kinema_app STATIC
  kinema/json_writer.cpp
  kinema/replay.cpp
  kinema/event_json.cpp
  kinema/cli_args.cpp
  kinema/cmd_events.cpp
  kinema/cmd_attitude.cpp
  kinema/cmd_simulate.cpp
  kinema/cmd_eval.cpp
  kinema/attitude_score.cpp
)
target_compile_options(kinema_app PRIVATE ${KINEMA_WARNINGS})
target_include_directories(kinema_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(kinema_app PUBLIC KINEMA_VERSION="${PROJECT_VERSION}")
target_link_libraries(kinema_app PUBLIC drivers engine)

add_executable(kinema kinema/main.cpp)
target_compile_options(kinema PRIVATE ${KINEMA_WARNINGS})
target_link_libraries(kinema PRIVATE kinema_app)
install(TARGETS kinema RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
