# The fleet (docs/fleet.md): a robot's outbox sent through an MQTT broker, and the server that
# merges every robot's into a central map. libmosquitto is private, in the files that include it,
# when CBOSTM_WITH_MQTT is on; without it the component says so when asked to connect.
cbostm_add_component(fleet
  SOURCES broker.cpp
  PUBLIC cbostm::map
  PRIVATE fmt::fmt)
if(CBOSTM_WITH_MQTT)
  target_sources(cbostm_fleet PRIVATE mqtt_client.cpp fleet_publisher.cpp fleet_server.cpp)
  target_link_libraries(cbostm_fleet PRIVATE cbostm_mosquitto)
  target_compile_definitions(cbostm_fleet PRIVATE CBOSTM_WITH_MQTT=1)
else()
  target_sources(cbostm_fleet PRIVATE fleet_unavailable.cpp)
endif()
