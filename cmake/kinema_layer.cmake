# kinema_core_library(NAME SOURCES...): a core layer library that obeys the
# firmware rules (no exceptions, no RTTI) and installs its headers under
# include/kinema/<folder>/ so that '#include "engine/x.hpp"' works for users.
function(kinema_core_library name)
  add_library(${name} STATIC ${ARGN})
  add_library(kinema::${name} ALIAS ${name})
  target_compile_options(${name} PRIVATE ${KINEMA_WARNINGS} -fno-exceptions -fno-rtti)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kinema>)
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  # CONFIGURE_DEPENDS: a header added later is installed without a manual re-configure.
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  install(TARGETS ${name} EXPORT kinemaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kinema/${folder})
endfunction()
