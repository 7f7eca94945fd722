# Finds the two OpenCV modules the tests and benchmarks compare against (core, calib3d) from
# Debian's split packages libopencv-core-dev and libopencv-calib3d-dev. Those packages carry the
# headers and libraries but not OpenCVConfig.cmake, which only the meta package libopencv-dev
# ships (with contrib, dnn, VTK and Qt behind it), so find_package(OpenCV) cannot be used.
#
# Result: OpenCVCalib3d_FOUND, OpenCVCalib3d_VERSION, imported targets OpenCV::core and
# OpenCV::calib3d (which brings OpenCV::core).
include(FindPackageHandleStandardArgs)

find_path(OpenCVCalib3d_INCLUDE_DIR opencv2/calib3d.hpp PATH_SUFFIXES opencv4)
find_library(OpenCVCalib3d_CORE_LIBRARY opencv_core)
find_library(OpenCVCalib3d_CALIB3D_LIBRARY opencv_calib3d)

if(OpenCVCalib3d_INCLUDE_DIR AND EXISTS "${OpenCVCalib3d_INCLUDE_DIR}/opencv2/core/version.hpp")
  file(STRINGS "${OpenCVCalib3d_INCLUDE_DIR}/opencv2/core/version.hpp" version_lines
       REGEX "^#define CV_VERSION_(MAJOR|MINOR|REVISION) +[0-9]+")
  foreach(part MAJOR MINOR REVISION)
    string(REGEX REPLACE ".*#define CV_VERSION_${part} +([0-9]+).*" "\\1" v_${part}
           "${version_lines}")
  endforeach()
  set(OpenCVCalib3d_VERSION "${v_MAJOR}.${v_MINOR}.${v_REVISION}")
endif()

find_package_handle_standard_args(OpenCVCalib3d
  REQUIRED_VARS OpenCVCalib3d_CALIB3D_LIBRARY OpenCVCalib3d_CORE_LIBRARY OpenCVCalib3d_INCLUDE_DIR
  VERSION_VAR OpenCVCalib3d_VERSION
  REASON_FAILURE_MESSAGE "install libopencv-core-dev and libopencv-calib3d-dev, or configure with -DDATRI_BUILD_TESTS=OFF -DDATRI_BUILD_BENCHMARKS=OFF")

if(OpenCVCalib3d_FOUND AND NOT TARGET OpenCV::calib3d)
  add_library(OpenCV::core UNKNOWN IMPORTED)
  set_target_properties(OpenCV::core PROPERTIES
    IMPORTED_LOCATION "${OpenCVCalib3d_CORE_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCVCalib3d_INCLUDE_DIR}")
  add_library(OpenCV::calib3d UNKNOWN IMPORTED)
  set_target_properties(OpenCV::calib3d PROPERTIES
    IMPORTED_LOCATION "${OpenCVCalib3d_CALIB3D_LIBRARY}"
    INTERFACE_LINK_LIBRARIES OpenCV::core)
endif()
mark_as_advanced(OpenCVCalib3d_INCLUDE_DIR OpenCVCalib3d_CORE_LIBRARY OpenCVCalib3d_CALIB3D_LIBRARY)
