# FindOSMesa: locates Mesa's off-screen GL library.
# Defines OSMesa_FOUND and the imported target OSMesa::OSMesa.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_OSMesa QUIET osmesa)
endif()
find_path(OSMesa_INCLUDE_DIR GL/osmesa.h HINTS ${PC_OSMesa_INCLUDE_DIRS})
find_library(OSMesa_LIBRARY NAMES OSMesa OSMesa32 HINTS ${PC_OSMesa_LIBRARY_DIRS})
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OSMesa REQUIRED_VARS OSMesa_LIBRARY OSMesa_INCLUDE_DIR
                                  VERSION_VAR PC_OSMesa_VERSION)
if(OSMesa_FOUND AND NOT TARGET OSMesa::OSMesa)
  add_library(OSMesa::OSMesa UNKNOWN IMPORTED)
  set_target_properties(OSMesa::OSMesa PROPERTIES
    IMPORTED_LOCATION "${OSMesa_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OSMesa_INCLUDE_DIR}")
endif()
mark_as_advanced(OSMesa_INCLUDE_DIR OSMesa_LIBRARY)
