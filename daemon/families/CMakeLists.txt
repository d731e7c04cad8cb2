# The driver families: one entry each (<family>_family.cpp), listed in families.cpp. Every
# pb_driver_* library drivers/ declared is linked here, and only here.
get_property(_pb_families GLOBAL PROPERTY PB_DRIVER_FAMILIES)
pb_daemon_module(NAME pb_families
  SOURCES families.cpp device_discovery.cpp mobiflight_listing.cpp
          sim_family.cpp hid_family.cpp modbus_family.cpp can_family.cpp gpio_family.cpp maestro_family.cpp
          pca9685_family.cpp stepper_family.cpp mobiflight_family.cpp
  LIBS pb_config pb_drivers ${_pb_families})
