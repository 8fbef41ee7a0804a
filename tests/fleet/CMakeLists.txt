# The fleet (docs/fleet.md): the map's side without a broker, then robots, server and a real
# Mosquitto on the loopback address, through a fault proxy of our own.
cbostm_add_test(test_fleet_map test_fleet_map.cpp)
target_link_libraries(test_fleet_map PRIVATE SQLite::SQLite3)
if(CBOSTM_WITH_MQTT AND CBOSTM_MOSQUITTO_BROKER)
  cbostm_add_test(test_fleet_faults test_fleet_faults.cpp mosquitto_broker.cpp fault_proxy.cpp)
  target_link_libraries(test_fleet_faults PRIVATE cbostm_patrol_scene SQLite::SQLite3 fmt::fmt)
  target_compile_definitions(test_fleet_faults PRIVATE CBOSTM_MOSQUITTO_BROKER="${CBOSTM_MOSQUITTO_BROKER}")
  add_dependencies(test_fleet_faults cboscan)
endif()
