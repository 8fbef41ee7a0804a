# libmosquitto (Debian libmosquitto-dev), found by pkg-config: the fleet's MQTT client (src/fleet,
# docs/fleet.md). Defines the target cbostm_mosquitto and CBOSTM_WITH_MQTT, ON by default when
# found; without it the library and cboscan build, and `patrol --publish` and `fleet serve` say
# that this build has no MQTT.
find_package(PkgConfig QUIET)
set(_mqtt_found OFF)
if(PkgConfig_FOUND)
  pkg_check_modules(CBOSTM_MOSQUITTO QUIET libmosquitto)
  if(CBOSTM_MOSQUITTO_FOUND)
    set(_mqtt_found ON)
  endif()
endif()
option(CBOSTM_WITH_MQTT "Build the fleet's MQTT client against libmosquitto (default: ON when found)" ${_mqtt_found})
if(CBOSTM_WITH_MQTT AND NOT _mqtt_found)
  message(FATAL_ERROR "CBOSTM_WITH_MQTT is ON but libmosquitto (pkg-config libmosquitto) is missing. "
                      "Run tools/install-deps.sh, or configure with -DCBOSTM_WITH_MQTT=OFF (docs/fleet.md).")
endif()
if(CBOSTM_WITH_MQTT)
  find_library(CBOSTM_MOSQUITTO_LIBRARY NAMES ${CBOSTM_MOSQUITTO_LIBRARIES} HINTS ${CBOSTM_MOSQUITTO_LIBRARY_DIRS})
  mark_as_advanced(CBOSTM_MOSQUITTO_LIBRARY)
  # Imported, so that the install export does not need it (it is a private dependency).
  add_library(cbostm_mosquitto INTERFACE IMPORTED GLOBAL)
  set_target_properties(cbostm_mosquitto PROPERTIES
                        INTERFACE_INCLUDE_DIRECTORIES "${CBOSTM_MOSQUITTO_INCLUDE_DIRS}"
                        INTERFACE_LINK_LIBRARIES "${CBOSTM_MOSQUITTO_LIBRARY}")
  find_program(CBOSTM_MOSQUITTO_BROKER mosquitto PATHS /usr/sbin /usr/local/sbin)
  message(STATUS "cbostm: fleet MQTT on (CBOSTM_WITH_MQTT, libmosquitto ${CBOSTM_MOSQUITTO_VERSION})")
else()
  message(STATUS "cbostm: fleet MQTT off (${_mqtt_found} libmosquitto; CBOSTM_WITH_MQTT=${CBOSTM_WITH_MQTT})")
endif()
