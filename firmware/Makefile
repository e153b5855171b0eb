# Arm3R firmware: build for the Arduino Mega 2560 with Debian's gcc-avr, avr-libc and the real
# Arduino AVR core (arduino-core-avr), and run the host tests (g++ with GoogleTest).
#
#   make            build build/arm3r.hex and print its flash and RAM use
#   make test       the above, then the host tests (what `npm run test:firmware` runs)
#   make ide-check  compile the sketch with arduino-builder, as the Arduino IDE 1.8 would (Debian's
#                   `arduino-builder` package; it does not need Java or the IDE)
#   make fuzz       build the libFuzzer target and run it briefly (clang)
#   make upload PORT=/dev/ttyACM0   flash a real board with avrdude
#   make clean

ARDUINO_DIR ?= /usr/share/arduino
AVR_CORE ?= $(ARDUINO_DIR)/hardware/arduino/avr
BUILD ?= build
PORT ?= /dev/ttyACM0

MCU = atmega2560
AVR_FLAGS = -mmcu=$(MCU) -DF_CPU=16000000L -DARDUINO=10807 -DARDUINO_AVR_MEGA2560 -DARDUINO_ARCH_AVR \
  -Os -g -ffunction-sections -fdata-sections -MMD \
  -DDECIMAL_DIG=__DECIMAL_DIG__
# DECIMAL_DIG: gcc-avr 5.4 lacks it and the core's WString.cpp needs it.
AVR_INC = -I$(AVR_CORE)/cores/arduino -I$(AVR_CORE)/variants/mega -I$(AVR_CORE)/libraries/Wire/src \
  -I$(AVR_CORE)/libraries/Wire/src/utility -Iarm3r
AVR_CXXFLAGS = $(AVR_FLAGS) -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics -Wall
AVR_CFLAGS = $(AVR_FLAGS) -std=gnu11

CORE_DIR = $(AVR_CORE)/cores/arduino
CORE_SRC = $(wildcard $(CORE_DIR)/*.c) $(wildcard $(CORE_DIR)/*.cpp) $(wildcard $(CORE_DIR)/*.S)
WIRE_SRC = $(AVR_CORE)/libraries/Wire/src/Wire.cpp $(AVR_CORE)/libraries/Wire/src/utility/twi.c
SKETCH_SRC = $(wildcard arm3r/*.cpp)

CORE_OBJ = $(patsubst $(CORE_DIR)/%,$(BUILD)/core/%.o,$(CORE_SRC))
WIRE_OBJ = $(BUILD)/lib/Wire.cpp.o $(BUILD)/lib/twi.c.o
SKETCH_OBJ = $(patsubst arm3r/%,$(BUILD)/sketch/%.o,$(SKETCH_SRC)) $(BUILD)/sketch/arm3r.ino.cpp.o

# The pure core: the protocol, parser, motion and calibration logic, built on the host too.
PURE_SRC = arm3r/crc16.cpp arm3r/frame.cpp arm3r/command.cpp arm3r/settings.cpp arm3r/calibration.cpp \
  arm3r/motion.cpp arm3r/report.cpp arm3r/lineio.cpp arm3r/protocol.cpp arm3r/display.cpp
TEST_SRC = $(wildcard test/*_test.cpp) test/session.cpp
HOST_CXX ?= g++
MAKEFLAGS += -j2
HOST_CXXFLAGS = -std=c++17 -O1 -g -Wall -Wextra -Werror -Iarm3r -Itest -DARM3R_VECTORS=\"$(CURDIR)/test/vectors.txt\"

.PHONY: all size test host-test ide-check fuzz fuzz-smoke upload clean

all: $(BUILD)/arm3r.hex size

$(BUILD)/core/%.o: $(CORE_DIR)/%
	@mkdir -p $(dir $@)
	@case "$<" in \
	  *.c) avr-gcc $(AVR_CFLAGS) -w $(AVR_INC) -c $< -o $@ ;; \
	  *.S) avr-gcc $(AVR_FLAGS) -x assembler-with-cpp $(AVR_INC) -c $< -o $@ ;; \
	  *) avr-g++ $(AVR_CXXFLAGS) -w $(AVR_INC) -c $< -o $@ ;; \
	esac

$(BUILD)/lib/Wire.cpp.o: $(AVR_CORE)/libraries/Wire/src/Wire.cpp
	@mkdir -p $(dir $@)
	@avr-g++ $(AVR_CXXFLAGS) -w $(AVR_INC) -c $< -o $@

$(BUILD)/lib/twi.c.o: $(AVR_CORE)/libraries/Wire/src/utility/twi.c
	@mkdir -p $(dir $@)
	@avr-gcc $(AVR_CFLAGS) -w $(AVR_INC) -c $< -o $@

$(BUILD)/sketch/%.cpp.o: arm3r/%.cpp
	@mkdir -p $(dir $@)
	@echo "  AVR  $<"
	@avr-g++ $(AVR_CXXFLAGS) -Wextra $(AVR_INC) -c $< -o $@

# The IDE prepends Arduino.h to the .ino and compiles it as C++; do the same.
$(BUILD)/sketch/arm3r.ino.cpp: arm3r/arm3r.ino
	@mkdir -p $(dir $@)
	@{ echo '#include <Arduino.h>'; echo '#line 1 "arm3r.ino"'; cat $<; } > $@

$(BUILD)/sketch/arm3r.ino.cpp.o: $(BUILD)/sketch/arm3r.ino.cpp
	@echo "  AVR  arm3r/arm3r.ino"
	@avr-g++ $(AVR_CXXFLAGS) $(AVR_INC) -c $< -o $@

# Archive the core (as the IDE does) so that --gc-sections and the archive keep unused parts,
# such as HardwareSerial's interrupt handlers, out of the image.
$(BUILD)/core.a: $(CORE_OBJ)
	@rm -f $@
	@avr-gcc-ar rcs $@ $^

$(BUILD)/arm3r.elf: $(SKETCH_OBJ) $(WIRE_OBJ) $(BUILD)/core.a
	@echo "  LINK $@"
	@avr-gcc -mmcu=$(MCU) -Os -Wl,--gc-sections -o $@ $(SKETCH_OBJ) $(WIRE_OBJ) $(BUILD)/core.a -lm

$(BUILD)/arm3r.hex: $(BUILD)/arm3r.elf
	@avr-objcopy -O ihex -R .eeprom $< $@

# Flash and RAM use. RAM = .data + .bss (static); the stack comes on top of it.
size: $(BUILD)/arm3r.elf
	@avr-size -A $< | awk '/^\.text/{t=$$2} /^\.data/{d=$$2} /^\.bss/{b=$$2} \
	  END{printf "arm3r: flash %d bytes (%.1f%% of 253952), RAM %d bytes static (%.1f%% of 8192)\n", t+d, 100*(t+d)/253952, d+b, 100*(d+b)/8192}'

$(BUILD)/host/%.o: %.cpp
	@mkdir -p $(dir $@)
	@echo "  HOST $<"
	@$(HOST_CXX) $(HOST_CXXFLAGS) -c $< -o $@

$(BUILD)/host/tests: $(addprefix $(BUILD)/host/,$(PURE_SRC:.cpp=.o) $(TEST_SRC:.cpp=.o))
	@echo "  HOST $@"
	@$(HOST_CXX) -o $@ $^ -lgtest -lgtest_main -pthread

host-test: $(BUILD)/host/tests
	$(BUILD)/host/tests --gtest_brief=1

# The IDE check runs when arduino-builder is installed, the fuzz smoke run when clang is;
# scripts/setup.sh installs both.
test: all host-test $(if $(shell command -v arduino-builder),ide-check) $(if $(shell command -v clang++),fuzz-smoke)

# The smoke run in `make test` is the same run every time: a fixed seed, a fixed number of inputs,
# from the seeds alone (its new inputs go to a folder emptied first), as the unit tests' property
# checks run from a fixed seed. A busy machine only makes it slower, and a failure replays.
# `make fuzz` explores: a random seed, for FUZZ_SECONDS, growing build/fuzz/corpus.
FUZZ_SMOKE_RUNS ?= 30000
FUZZ_SMOKE_SEED ?= 1

fuzz-smoke: $(BUILD)/fuzz/protocol_fuzz
	@rm -rf $(BUILD)/fuzz/smoke && mkdir -p $(BUILD)/fuzz/smoke
	@echo "  FUZZ $(FUZZ_SMOKE_RUNS) inputs over the receive path (seed $(FUZZ_SMOKE_SEED))"
	@$(BUILD)/fuzz/protocol_fuzz -seed=$(FUZZ_SMOKE_SEED) -runs=$(FUZZ_SMOKE_RUNS) -max_len=512 \
	  -print_final_stats=1 $(BUILD)/fuzz/smoke test/fuzz-seeds >$(BUILD)/fuzz.log 2>&1; status=$$?; \
	  grep -E 'stat::(number_of_executed_units|average_exec_per_sec)|ERROR|SUMMARY|crash-' $(BUILD)/fuzz.log; \
	  exit $$status

# Compile the sketch folder exactly as the Arduino IDE 1.8 would (arduino-builder, with the
# IDE's sketch preprocessing, library detection and LTO flags of platform.txt).
ide-check:
	@command -v arduino-builder >/dev/null || { echo "arduino-builder not installed (apt-get install arduino-builder)"; exit 1; }
	@mkdir -p $(BUILD)/ide $(BUILD)/ide-libs
	@echo "  IDE  arm3r/arm3r.ino (arduino-builder, as the Arduino IDE compiles it)"
	@arduino-builder -compile -hardware $(ARDUINO_DIR)/hardware\
	  -hardware /usr/share/arduino-builder -tools /usr/bin -libraries $(BUILD)/ide-libs -fqbn arduino:avr:mega:cpu=atmega2560 \
	  -prefs compiler.cpp.extra_flags=-DDECIMAL_DIG=__DECIMAL_DIG__ -build-path $(abspath $(BUILD)/ide) \
	  -warnings default arm3r/arm3r.ino >$(BUILD)/ide.log 2>&1; \
	  status=$$?; grep -v -e 'twi.c' -e 'fallthrough' -e '^ *^$$' $(BUILD)/ide.log; exit $$status

FUZZ_SECONDS ?= 20
fuzz: $(BUILD)/fuzz/protocol_fuzz
	@mkdir -p $(BUILD)/fuzz/corpus
	$(BUILD)/fuzz/protocol_fuzz -max_total_time=$(FUZZ_SECONDS) -max_len=512 -print_final_stats=1 \
	  $(BUILD)/fuzz/corpus test/fuzz-seeds

$(BUILD)/fuzz/protocol_fuzz: $(PURE_SRC) test/protocol_fuzz.cpp test/session.cpp test/session.h test/fake_hal.h
	@mkdir -p $(dir $@)
	@echo "  FUZZ $@"
	@clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
	  -Iarm3r -Itest -o $@ $(PURE_SRC) test/protocol_fuzz.cpp test/session.cpp

upload: $(BUILD)/arm3r.hex
	avrdude -p m2560 -c wiring -P $(PORT) -b 115200 -D -U flash:w:$<:i

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
