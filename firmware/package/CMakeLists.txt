# The robot's Debian package, llrr-controller_<version>_<arch>.deb (CPack DEB): the robot
# program, the robot board's files as conffiles under /etc/llrr, the session service, the CAN
# bring-up and the service account. Only llrr-controller and llrr-rtcheck are installed: host
# tools, tests and the simulator never reach the robot. `cmake --workflow --preset package-amd64` (or
# package-arm64, package-armhf) builds it into build/package-<arch>/.
if(NOT TARGET llrr-controller)
  return()
endif()

set(_board ${LLRR_ROOT}/boards/llrr-controller)
# llrr-rtcheck: the loop's pacing with an empty cycle, to judge the robot's kernel (firmware/rtcheck/).
install(TARGETS llrr-controller llrr-rtcheck RUNTIME DESTINATION bin)
# Absolute destinations: the package's own layout, whatever the install prefix.
install(FILES ${_board}/board.yaml ${_board}/robot.yaml ${_board}/can.yaml ${_board}/llrr.dbc
        DESTINATION /etc/llrr)
install(FILES ${LLRR_ROOT}/boards/patients/reference.yaml DESTINATION /etc/llrr RENAME patient.yaml)
install(FILES ${_board}/system/llrr-controller@.service DESTINATION /lib/systemd/system)
install(FILES ${_board}/system/80-llrr-can0.network ${_board}/system/80-llrr-can0.link
        DESTINATION /lib/systemd/network)
install(FILES ${_board}/system/llrr.sysusers DESTINATION /usr/lib/sysusers.d RENAME llrr.conf)
install(FILES ${LLRR_ROOT}/firmware/README.md ${LLRR_ROOT}/hal/can_protocol/PROTOCOL.md
        DESTINATION share/doc/llrr-controller)
install(FILES ${LLRR_ROOT}/LICENSE DESTINATION share/doc/llrr-controller RENAME copyright)

# Debian's architecture names for the CPUs the controller runs on.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(_deb_arch amd64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^armv7")
  set(_deb_arch armhf)
else()
  message(FATAL_ERROR "firmware/package: no Debian architecture for CMAKE_SYSTEM_PROCESSOR '${CMAKE_SYSTEM_PROCESSOR}'")
endif()

# Conffiles: dpkg keeps an engineer's edits of these across upgrades.
set(_conffiles ${CMAKE_CURRENT_BINARY_DIR}/conffiles)
file(WRITE ${_conffiles} "")
foreach(_f board.yaml robot.yaml can.yaml llrr.dbc patient.yaml)
  file(APPEND ${_conffiles} "/etc/llrr/${_f}\n")
endforeach()
# CPack copies the maintainer scripts with their permissions.
file(COPY ${CMAKE_CURRENT_SOURCE_DIR}/postinst ${CMAKE_CURRENT_SOURCE_DIR}/postrm
     DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/scripts
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME llrr-controller)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "The LLRR authors <llrr@users.noreply.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "LLRR rehabilitation robot controller (3-DOF lower limb, CAN drives)")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "The controller of a 3-DOF lower-limb rehabilitation robot: one session per\n run of llrr-controller@<exercise>.service against three DC-motor drives on can0.")
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_deb_arch})
set(CPACK_DEBIAN_FILE_NAME "llrr-controller_${PROJECT_VERSION}_${_deb_arch}.deb")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Written out rather than computed by dpkg-shlibdeps, which cannot read a cross build's
# libraries; the package test checks that they cover every library the program needs.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1 (>= 3.0), libyaml-cpp0.7 (>= 0.7.0), libsocketcan2 (>= 0.0.12), systemd (>= 252)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils, rt-tests")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_conffiles};${CMAKE_CURRENT_BINARY_DIR}/scripts/postinst;${CMAKE_CURRENT_BINARY_DIR}/scripts/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
