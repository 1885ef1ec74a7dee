# The vision layer's system libraries, as imported targets: OpenCV's core, imgproc and calib3d
# (Debian's libopencv-*-dev ship no CMake configuration without the whole of libopencv-dev), and the
# headers of EGL and OSMesa, whose libraries the layer opens at run time (src/vision/gl_context.cpp
# says why). Included by the build and by the installed package (visforceConfig.cmake).
include_guard(GLOBAL)

function(_visforce_import_library target header library)
  if(TARGET ${target})
    return()
  endif()
  string(MAKE_C_IDENTIFIER "VISFORCE_${library}" var)
  find_library(${var}_LIBRARY NAMES ${library})
  find_path(${var}_INCLUDE_DIR ${header} PATH_SUFFIXES opencv4)
  if(NOT ${var}_LIBRARY OR NOT ${var}_INCLUDE_DIR)
    message(FATAL_ERROR "visforce's vision layer needs ${library} (${header}): run scripts/install-deps.sh "
                        "(Debian: libopencv-imgproc-dev, libopencv-calib3d-dev, libegl-dev, libosmesa6-dev)")
  endif()
  add_library(${target} UNKNOWN IMPORTED)
  set_target_properties(${target} PROPERTIES IMPORTED_LOCATION "${${var}_LIBRARY}"
                                             INTERFACE_INCLUDE_DIRECTORIES "${${var}_INCLUDE_DIR}")
endfunction()

_visforce_import_library(visforce_deps::opencv_core opencv2/core.hpp opencv_core)
_visforce_import_library(visforce_deps::opencv_imgproc opencv2/imgproc.hpp opencv_imgproc)
_visforce_import_library(visforce_deps::opencv_calib3d opencv2/calib3d.hpp opencv_calib3d)
function(_visforce_import_headers target header package)
  if(TARGET ${target})
    return()
  endif()
  string(MAKE_C_IDENTIFIER "VISFORCE_${target}" var)
  find_path(${var}_INCLUDE_DIR ${header})
  if(NOT ${var}_INCLUDE_DIR)
    message(FATAL_ERROR "visforce's vision layer needs ${header}: run scripts/install-deps.sh (Debian: ${package})")
  endif()
  add_library(${target} INTERFACE IMPORTED)
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${${var}_INCLUDE_DIR}")
endfunction()

_visforce_import_headers(visforce_deps::egl_headers EGL/egl.h libegl-dev)
_visforce_import_headers(visforce_deps::osmesa_headers GL/osmesa.h libosmesa6-dev)
