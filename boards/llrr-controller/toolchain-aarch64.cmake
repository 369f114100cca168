# Cross build for a Raspberry-Pi-class arm64 controller board with Debian's cross compiler
# and multiarch libraries (`.ci/install-deps --cross` installs them).
# Tests run under qemu-user: ctest prefixes every test command with the emulator.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Multiarch: find_package looks in /usr/lib/aarch64-linux-gnu, never in the host's libraries.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# yaml-cpp's arm64 development files live in a private prefix (.ci/install-deps says why).
list(APPEND CMAKE_PREFIX_PATH /opt/llrr-cross/arm64/usr)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
# pkg-config (libsocketcan) must read the target's .pc files, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
