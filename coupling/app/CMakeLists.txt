# The `tumbler` program: its subcommands and the mill run (build -> schedule -> loop -> write).
# The plotting module (coupling/plot/) and the reference data it draws (validation/reference/)
# are copied beside the program, to <build>/share/tumbler/, as `install` puts them in
# <prefix>/share/tumbler/ beside <prefix>/bin/tumbler: the program finds them from its own path.
find_package(CLI11 QUIET)

add_library(tumbler_app STATIC
  src/mill_run.cc
  src/plot_module.cc
  src/signal_commands.cc
  src/run_schedule.cc)
target_include_directories(tumbler_app PUBLIC include)
target_link_libraries(tumbler_app PUBLIC tumbler_signal tumbler_io tumbler_exchange tumbler_analysis tumbler_case)
target_compile_definitions(tumbler_app PRIVATE TUMBLER_VERSION="${PROJECT_VERSION}")
if(NOT TUMBLER_LEAN)
  # The deal.II model's own commands (`tumbler mesh`, `tumbler liner`) and MPI.
  target_sources(tumbler_app PRIVATE src/liner_mesh_command.cc src/liner_run.cc)
  target_compile_definitions(tumbler_app PUBLIC TUMBLER_WITH_DEAL_II)
endif()

set(TUMBLER_SHARE_DIR ${PROJECT_BINARY_DIR}/share/tumbler)
add_custom_target(tumbler_share
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/coupling/plot ${TUMBLER_SHARE_DIR}/plot
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/validation/reference
          ${TUMBLER_SHARE_DIR}/reference
  COMMENT "Copying the plotting module and reference data to share/tumbler")

add_executable(tumbler src/main.cc)
target_link_libraries(tumbler PRIVATE tumbler_app)
add_dependencies(tumbler tumbler_share)
set_target_properties(tumbler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

include(GNUInstallDirs)
install(TARGETS tumbler RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/coupling/plot/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tumbler/plot
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/validation/reference/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tumbler/reference)
