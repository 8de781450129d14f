# main.cc plus one *_command.cc per subcommand.
file(GLOB RANGEBREP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
target_sources(rangebrep_cli PRIVATE ${RANGEBREP_CLI_SOURCES})
