#!/usr/bin/env bash
# Builds a generated quadlab rig sketch for the Arduino Uno (ATmega328P, 16 MHz) with avr-g++
# against Debian's Arduino core (arduino-core-avr), without the Arduino IDE:
#   firmware/build.sh SKETCH_DIR OUT_DIR
# writes OUT_DIR/quadlab_rig.elf, .hex, .map and prints avr-size's flash/RAM use. The sketch's own
# translation unit is compiled with -Wall -Wextra -Werror (it must be warning-free); the core and
# Wire are third-party code, compiled with the same flags as the Arduino IDE uses.
set -euo pipefail
sketch=${1:?usage: build.sh SKETCH_DIR OUT_DIR}
out=${2:?usage: build.sh SKETCH_DIR OUT_DIR}
core_root=${ARDUINO_AVR_ROOT:-/usr/share/arduino/hardware/arduino/avr}
for tool in avr-gcc avr-g++ avr-objcopy avr-size; do
  command -v "$tool" >/dev/null || { echo "build.sh: $tool not found (run scripts/install-deps.sh)" >&2; exit 2; }
done
[[ -d "$core_root/cores/arduino" ]] || { echo "build.sh: no Arduino core at $core_root (package arduino-core-avr)" >&2; exit 2; }
[[ -f "$sketch/quadlab_rig.ino" ]] || { echo "build.sh: $sketch/quadlab_rig.ino not found (run quadlab firmware first)" >&2; exit 2; }

mkdir -p "$out/obj/core" "$out/obj/wire"
mcu=(-mmcu=atmega328p -DF_CPU=16000000L -DARDUINO=10807 -DARDUINO_AVR_UNO -DARDUINO_ARCH_AVR)
# Debian's avr-gcc 5.4 lacks DECIMAL_DIG, which the core's Print.cpp needs.
common=("${mcu[@]}" -DDECIMAL_DIG=__DECIMAL_DIG__ -Os -g -flto -ffunction-sections -fdata-sections
        -I"$core_root/cores/arduino" -I"$core_root/variants/standard"
        -I"$core_root/libraries/Wire/src" -I"$core_root/libraries/Wire/src/utility")
cflags=("${common[@]}" -std=gnu11)
cxxflags=("${common[@]}" -std=gnu++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics)

objs=()
compile() {  # compile SRC OBJ FLAGS...
  local src=$1 obj=$2; shift 2
  if [[ ! -f "$obj" || "$src" -nt "$obj" ]]; then
    case "$src" in
      *.c) avr-gcc "${cflags[@]}" "$@" -c "$src" -o "$obj" ;;
      *.S) avr-gcc "${mcu[@]}" -x assembler-with-cpp -flto -c "$src" -o "$obj" ;;
      *) avr-g++ "${cxxflags[@]}" "$@" -c "$src" -o "$obj" ;;
    esac
  fi
  objs+=("$obj")
}
for src in "$core_root"/cores/arduino/*.{c,cpp,S}; do
  [[ -e "$src" ]] || continue
  base=$(basename "$src"); [[ "$base" == main.cpp ]] && continue
  compile "$src" "$out/obj/core/$base.o" -w
done
compile "$core_root/cores/arduino/main.cpp" "$out/obj/core/main.cpp.o" -w
compile "$core_root/libraries/Wire/src/Wire.cpp" "$out/obj/wire/Wire.cpp.o" -w
compile "$core_root/libraries/Wire/src/utility/twi.c" "$out/obj/wire/twi.c.o" -w

# The sketch: .ino → .cpp as the IDE does (Arduino.h first), then the strict build.
{ echo '#include <Arduino.h>'; echo "#line 1 \"$sketch/quadlab_rig.ino\""; cat "$sketch/quadlab_rig.ino"; } \
  > "$out/obj/quadlab_rig.ino.cpp"
avr-g++ "${cxxflags[@]}" -Wall -Wextra -Werror -I"$sketch" -c "$out/obj/quadlab_rig.ino.cpp" \
  -o "$out/obj/quadlab_rig.ino.o"
objs+=("$out/obj/quadlab_rig.ino.o")

avr-gcc "${mcu[@]}" -Os -g -flto -fuse-linker-plugin -Wl,--gc-sections -Wl,-Map,"$out/quadlab_rig.map" \
  -o "$out/quadlab_rig.elf" "${objs[@]}" -lm
avr-objcopy -O ihex -R .eeprom "$out/quadlab_rig.elf" "$out/quadlab_rig.hex"
avr-size -C --mcu=atmega328p "$out/quadlab_rig.elf"
