# Cross build for the arm64 handheld with Debian's crossbuild-essential-arm64.
#
# Target libraries come from an arm64 sysroot that toolchains/make-arm64-sysroot.sh
# extracts from Debian's archive (default: build/sysroot-arm64; override with
# -DWAYWORD_ARM64_SYSROOT=... or the environment variable of the same name). A sysroot
# keeps the host's packages untouched, which multiarch cannot do for OpenCV.
# Tests run through qemu-aarch64 with the sysroot as its library root, so plain
# `ctest` works on an x86 machine.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

if(NOT WAYWORD_ARM64_SYSROOT)
  if(DEFINED ENV{WAYWORD_ARM64_SYSROOT})
    set(WAYWORD_ARM64_SYSROOT "$ENV{WAYWORD_ARM64_SYSROOT}")
  else()
    get_filename_component(WAYWORD_ARM64_SYSROOT
      "${CMAKE_CURRENT_LIST_DIR}/../build/sysroot-arm64" ABSOLUTE)
  endif()
endif()
set(WAYWORD_ARM64_SYSROOT "${WAYWORD_ARM64_SYSROOT}" CACHE PATH "arm64 sysroot" FORCE)
if(NOT EXISTS "${WAYWORD_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/libc.so")
  message(FATAL_ERROR "No arm64 sysroot at ${WAYWORD_ARM64_SYSROOT}: "
                      "run toolchains/make-arm64-sysroot.sh first")
endif()

set(CMAKE_SYSROOT "${WAYWORD_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${WAYWORD_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config must see the sysroot's .pc files only, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} "${WAYWORD_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${WAYWORD_ARM64_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${WAYWORD_ARM64_SYSROOT}")

find_program(WAYWORD_QEMU_AARCH64 qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${WAYWORD_QEMU_AARCH64};-L;${WAYWORD_ARM64_SYSROOT}")
