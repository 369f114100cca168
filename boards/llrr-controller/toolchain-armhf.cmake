# Cross build for a BeagleBone-class armhf controller board with Debian's cross compiler
# and multiarch libraries (`.ci/install-deps --cross` installs them: g++-arm-linux-gnueabihf,
# lib*-dev:armhf, and yaml-cpp's development files unpacked into /opt/llrr-cross/armhf).
# Tests run under qemu-user: ctest prefixes every test command with the emulator.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
list(APPEND CMAKE_PREFIX_PATH /opt/llrr-cross/armhf/usr)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm -L /usr/arm-linux-gnueabihf)
# pkg-config (libsocketcan) must read the target's .pc files, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
# GCC 12 on 32-bit targets reports a false -Wrestrict inside libstdc++'s std::string at -O3
# (GCC bug 105329, fixed in GCC 13): kept as a warning, not an error, for this compiler only.
set(CMAKE_CXX_FLAGS_INIT "-Wno-error=restrict")
