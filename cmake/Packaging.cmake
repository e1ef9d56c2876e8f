# The Debian package (docs/building.md, *Packages*): `cpack -G DEB` in a build folder packs what
# `cmake --install` installs, under /usr: bin/hairstudio and bin/hairgen, libhair's headers,
# static libraries and CMake package, the default head and demo styles in
# share/hairstudio/data (where the installed programs find them), the desktop entry, the icon and
# the style file's MIME type (app/desktop/). Binaries are stripped (static libraries of their
# debug information, libhair/CMakeLists.txt).
#
# Depends is what dpkg-shlibdeps (dpkg-dev) finds for the programs' shared libraries: Debian's
# runtime packages (Qt, VTK, TBB, OpenSSL, GMP, ...). Building against libhair needs the -dev
# packages HairStudioConfig.cmake looks for: Suggests. desktop-file-utils, shared-mime-info and
# hicolor-icon-theme update their caches from dpkg triggers: no maintainer scripts.

# The Maintainer field: whoever builds the package, as Debian's own tools (dch) take it:
# $DEBFULLNAME and $DEBEMAIL (else $EMAIL) at configure time, else the project at this machine's
# name (lintian calls that address bogus: set DEBEMAIL or HAIR_PACKAGE_MAINTAINER for a release).
set(hair_email "$ENV{DEBEMAIL}")
if(hair_email STREQUAL "")
  set(hair_email "$ENV{EMAIL}")
endif()
if(NOT hair_email STREQUAL "")
  set(hair_maintainer "${hair_email}")
  if(NOT "$ENV{DEBFULLNAME}" STREQUAL "")
    set(hair_maintainer "$ENV{DEBFULLNAME} <${hair_email}>")
  endif()
else()
  cmake_host_system_information(RESULT hair_host QUERY HOSTNAME)
  set(hair_maintainer "Hair Studio developers <hairstudio@${hair_host}>")
endif()
set(HAIR_PACKAGE_MAINTAINER "${hair_maintainer}" CACHE STRING
    "Maintainer field of the Debian package (cpack -G DEB); default from DEBFULLNAME and DEBEMAIL")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hairstudio)
set(CPACK_PACKAGE_VENDOR "Hair Studio")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${HAIR_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "interactive styling of virtual hair")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
# Outside the build folder's own files: cpack's staging folder and the .deb go where -B says
# (the build folder by default).
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/packages)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${HAIR_PACKAGE_MAINTAINER}")
# The extended description, after the summary line (CPACK_PACKAGE_DESCRIPTION_SUMMARY); CPack
# indents its lines.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "Hair Studio styles hair on a 3D head: scalp triangles are grouped into wisps,
each shaped by one key strand (a Catmull-Rom spline), and every member strand
of a wisp is grown from it by a statistical model (density, lengths, offsets).
The same document and seed give the same strands, bit for bit.
.
This package has the desktop application (hairstudio), the command-line
generator (hairgen), libhair's headers, static libraries and CMake package
(find_package(HairStudio)), and the default head and demo styles.")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "libglm-dev, libeigen3-dev, libboost-dev, nlohmann-json3-dev, libtbb-dev, \
libssl-dev, libnanoflann-dev, libgmp-dev, libmpfr-dev")

include(CPack)
