#!/usr/bin/env bash
# The test command's setup step: everything `npm test` needs that is not an npm package.
# Idempotent and quick when all is present. Later parts of the project add their packages to
# SYSTEM_PACKAGES (firmware toolchain, fuzzing) rather than writing another script.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian package -> a file it installs, used to check for it without asking apt.
declare -A SYSTEM_PACKAGES=(
  [chromium]=/usr/bin/chromium
  # Firmware (make -C firmware test): the AVR toolchain, the Arduino core, the IDE's build tool
  # (arduino-builder alone installs in about 25 s and needs no Java), the host tests, the fuzzer.
  [make]=/usr/bin/make
  [g++]=/usr/bin/g++
  [gcc-avr]=/usr/bin/avr-gcc
  [binutils-avr]=/usr/bin/avr-size
  [avr-libc]=/usr/lib/avr/include/avr/io.h
  [arduino-core-avr]=/usr/share/arduino/hardware/arduino/avr/cores/arduino/Arduino.h
  [arduino-builder]=/usr/bin/arduino-builder
  [libgtest-dev]=/usr/include/gtest/gtest.h
  [clang]=/usr/bin/clang++
  [libclang-rt-14-dev]=/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a
)

missing=()
for pkg in "${!SYSTEM_PACKAGES[@]}"; do
  [ -e "${SYSTEM_PACKAGES[$pkg]}" ] || missing+=("$pkg")
done

# A machine with Playwright's own Chromium does not need Debian's.
if [ "${ARM3R_CHROMIUM:-}" != "" ]; then
  missing=("${missing[@]/chromium}")
fi

if [ "${#missing[@]}" -gt 0 ] && [ -n "${missing[*]// /}" ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "arm3r setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    # shellcheck disable=SC2068
    apt-get install -y -qq --no-install-recommends ${missing[@]} >/dev/null
  else
    echo "arm3r setup: missing system packages: ${missing[*]}" >&2
    echo "  install them with: sudo apt-get install ${missing[*]}" >&2
    echo "  (or set ARM3R_CHROMIUM to a Chromium binary for the browser tests)" >&2
    exit 1
  fi
fi

export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
node scripts/ensure-deps.mjs
