#!/bin/sh
# Builds the MobiFlight firmware (release 3.1.1, read in place from ../shared/firmware/mobiflight,
# never copied) for an Arduino Mega 2560 with Debian 12's AVR toolchain, the way PlatformIO's
# `mobiflight_mega` environment does: every .c/.cpp of the Arduino core (variant mega), Wire,
# EEPROM, CmdMessenger, LiquidCrystal_I2C, AccelStepper, Servo and firmware/src except
# MF_CustomDevice, with platformio.ini's defines.
#
#   build_firmware.sh SHARED_FIRMWARE_DIR OUT_DIR
# writes OUT_DIR/mobiflight_mega.elf (objects in OUT_DIR/obj). Needs avr-gcc (gcc-avr), avr-libc
# and arduino-core-avr. Two compilers at a time (the CI machine has two cores).
set -eu
src=$1
out=$2
core=/usr/share/arduino/hardware/arduino/avr
for tool in avr-gcc avr-g++; do
  command -v $tool >/dev/null || { echo "build_firmware.sh: $tool missing (apt-get install gcc-avr avr-libc)" >&2; exit 3; }
done
[ -d "$core/cores/arduino" ] || { echo "build_firmware.sh: $core missing (apt-get install arduino-core-avr)" >&2; exit 3; }
[ -d "$src/firmware/src" ] || { echo "build_firmware.sh: no firmware source at $src" >&2; exit 3; }

# Objects of an earlier version of this script (other flags) are not reused.
[ "$out/stamp" -nt "$0" ] || rm -rf "$out/obj" "$out/mobiflight_mega.elf"
mkdir -p "$out/obj"
# The two defines with a space in their value, as a forced include (no shell quoting games).
printf '#define MOBIFLIGHT_TYPE "MobiFlight Mega"\n#define MOBIFLIGHT_NAME "MobiFlight Mega"\n' > "$out/names.h"
fw=$src/firmware/src
incs="-I$core/cores/arduino -I$core/variants/mega -I$core/libraries/Wire/src -I$core/libraries/Wire/src/utility \
 -I$core/libraries/EEPROM/src -I$src/libs/CmdMessenger -I$src/libs/LiquidCrystal_I2C -I$src/libs/AccelStepper/src \
 -I$src/libs/Servo/src -I$fw"
for d in MF_Analog MF_Button MF_Encoder MF_InputShifter MF_DigInMux MF_LCDDisplay MF_Output MF_OutputShifter \
         MF_Segment MF_Servo MF_Stepper MF_Modules; do
  incs="$incs -I$fw/$d"
done
defs="-DMF_REDUCE_FUNCT_LEDCONTROL -DMAXCALLBACKS=35 -DSERIAL_RX_BUFFER_SIZE=96 -DMESSENGERBUFFERSIZE=96 \
 -DMAXSTREAMBUFFERSIZE=96 -DDEFAULT_TIMEOUT=5000 -DMF_SEGMENT_SUPPORT -DMF_LCD_SUPPORT -DMF_STEPPER_SUPPORT \
 -DMF_SERVO_SUPPORT -DMF_ANALOG_SUPPORT -DMF_OUTPUT_SHIFTER_SUPPORT -DMF_INPUT_SHIFTER_SUPPORT -DMF_MUX_SUPPORT \
 -DMF_DIGIN_MUX_SUPPORT -include $out/names.h \
 -DMEMLEN_CONFIG=1496 -DMEMLEN_NAMES_BUFFER=1000 -DMF_MAX_DEVICEMEM=1600 -DBUILD_VERSION=3.1.1 \
 -DCORE_BUILD_VERSION=3.1.1 -DF_CPU=16000000L -DARDUINO=10808 -DARDUINO_AVR_MEGA2560 -DARDUINO_ARCH_AVR \
 -DDECIMAL_DIG=__DECIMAL_DIG__"
common="-mmcu=atmega2560 -Os -flto -ffunction-sections -fdata-sections -w"
cflags="$common -std=gnu11"
cxxflags="$common -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics"

list=$out/sources.txt
{
  find "$core/cores/arduino" -maxdepth 1 \( -name '*.c' -o -name '*.cpp' -o -name '*.S' \)
  find "$core/libraries/Wire/src" "$core/libraries/EEPROM/src" -name '*.c' -o -name '*.cpp'
  find "$src/libs/CmdMessenger" -maxdepth 1 -name '*.cpp'
  find "$src/libs/LiquidCrystal_I2C" -maxdepth 1 -name '*.cpp'
  find "$src/libs/AccelStepper/src" -name '*.cpp'
  find "$src/libs/Servo/src/avr" -name '*.cpp'
  find "$fw" -path "$fw/MF_CustomDevice" -prune -o \( -name '*.c' -o -name '*.cpp' \) -print
} | sort > "$list"

export incs defs cflags cxxflags out
# One object per source, named after its path (two files may share a base name).
xargs -P 2 -n 1 sh -c '
  f=$1
  o=$out/obj/$(echo "$f" | sed "s|/|_|g").o
  [ "$o" -nt "$f" ] && exit 0
  case $f in
    *.cpp) avr-g++ $cxxflags $defs $incs -c "$f" -o "$o" ;;
    *.c)   avr-gcc $cflags $defs $incs -c "$f" -o "$o" ;;
    *.S)   avr-gcc -mmcu=atmega2560 -x assembler-with-cpp $defs $incs -c "$f" -o "$o" ;;
  esac' sh < "$list"
objs=$(sed "s|/|_|g; s|^|$out/obj/|; s|$|.o|" "$list")
# Linked again only when an object is newer than the ELF (a second build tree reuses it).
if [ ! -f "$out/mobiflight_mega.elf" ] || [ -n "$(find "$out/obj" -newer "$out/mobiflight_mega.elf" -name '*.o' | head -n 1)" ]; then
  # shellcheck disable=SC2086
  avr-gcc -mmcu=atmega2560 -Os -flto -fuse-linker-plugin -Wl,--gc-sections $objs -lm -o "$out/mobiflight_mega.elf.tmp"
  mv "$out/mobiflight_mega.elf.tmp" "$out/mobiflight_mega.elf"
fi
touch "$out/stamp"
avr-size "$out/mobiflight_mega.elf" | tail -1
