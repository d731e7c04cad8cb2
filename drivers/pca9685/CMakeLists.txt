# i2c: chips on Linux I2C buses through i2c-dev. The PCA9685 arithmetic, init sequence,
# register image and update planner, and the block split, are pure (pb_pca9685_pure: no OS, no
# Asio, no YAML) so their tests link only them.
pb_driver_pure(pb_pca9685_pure
  SOURCES pca9685_registers.cpp pca9685_init_sequence.cpp pca9685_image.cpp pca9685_update_planner.cpp
          i2c_block_split.cpp)
pb_driver_settings(pb_pca9685_settings SOURCES pca9685_settings.cpp LIBS pb_pca9685_pure)

# The driver family: /dev/i2c-N ioctls (linux/i2c-dev.h; no libi2c) on the Asio loop.
pb_driver_family(NAME pca9685
  SOURCES i2c_dev.cpp i2c_worker.cpp pca9685_driver.cpp
  LIBS pb_pca9685_settings)
