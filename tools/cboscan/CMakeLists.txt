# cboscan: a thin CLI over libcbostm, one file per subcommand.
add_executable(cboscan
  main.cpp
  classify_command.cpp
  record_command.cpp
  eval_command.cpp
  metrics_command.cpp
  progress.cpp
  show_command.cpp
  synth_command.cpp
  patrol_command.cpp
  map_command.cpp
  peers_command.cpp
  cli_common.cpp
  bag_input.cpp
  bag_command.cpp
  broker_options.cpp
  fleet_command.cpp
)
target_link_libraries(cboscan PRIVATE cbostm::cbostm CLI11::CLI11 fmt::fmt)
cbostm_target_options(cboscan)
install(TARGETS cboscan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
