# Static linking of the run-time dependencies (option SURGE_STATIC_DEPENDENCIES, docs/performance.md).
#
# Defines surge::yaml_cpp, surge::libyaml and surge::hdf5: the static archives of Debian's
# libyaml-cpp-dev, libyaml-dev and libhdf5-dev with the compression libraries HDF5's filters need (zlib, szip/libaec), or the shared
# targets of find_package when the option is off. HDF5's read-only S3 driver (the reason the shared
# library needs libcurl) is never referenced by surge, so the static link leaves it and libcurl out.

add_library(surge_yaml_cpp INTERFACE)
add_library(surge::yaml_cpp ALIAS surge_yaml_cpp)
# libyaml (Debian's libyaml-dev), the network loader's parser (src/io/yaml_tree.hpp): found by
# pkg-config, as it ships no CMake package; its archive when linking statically.
add_library(surge_libyaml INTERFACE)
add_library(surge::libyaml ALIAS surge_libyaml)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
add_library(surge_hdf5 INTERFACE)
add_library(surge::hdf5 ALIAS surge_hdf5)

if(NOT SURGE_STATIC_DEPENDENCIES)
  target_link_libraries(surge_yaml_cpp INTERFACE yaml-cpp)
  target_link_libraries(surge_libyaml INTERFACE PkgConfig::LIBYAML)
  target_link_libraries(surge_hdf5 INTERFACE hdf5::hdf5_cpp hdf5::hdf5)
  return()
endif()

# find_library searches the archive names only, so a missing .a is reported here, not at link time.
function(surge_find_static_archive variable name)
  find_library(${variable} NAMES lib${name}.a HINTS ${ARGN})
  if(NOT ${variable})
    message(FATAL_ERROR "SURGE_STATIC_DEPENDENCIES: lib${name}.a not found (install the Debian -dev package "
                        "with scripts/install-dependencies.sh, or configure with -DSURGE_STATIC_DEPENDENCIES=OFF)")
  endif()
endfunction()

surge_find_static_archive(SURGE_YAML_CPP_ARCHIVE yaml-cpp)
surge_find_static_archive(SURGE_LIBYAML_ARCHIVE yaml ${LIBYAML_LIBRARY_DIRS})
target_include_directories(surge_libyaml INTERFACE ${LIBYAML_INCLUDE_DIRS})
target_link_libraries(surge_libyaml INTERFACE ${SURGE_LIBYAML_ARCHIVE})
surge_find_static_archive(SURGE_ZLIB_ARCHIVE z)
surge_find_static_archive(SURGE_SZIP_ARCHIVE sz)
surge_find_static_archive(SURGE_AEC_ARCHIVE aec)
get_target_property(yaml_includes yaml-cpp INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(surge_yaml_cpp INTERFACE ${yaml_includes})
target_link_libraries(surge_yaml_cpp INTERFACE ${SURGE_YAML_CPP_ARCHIVE})
# With HDF5_USE_STATIC_LIBRARIES the hdf5:: targets name libhdf5_cpp.a and libhdf5.a.
target_link_libraries(surge_hdf5 INTERFACE hdf5::hdf5_cpp hdf5::hdf5 ${SURGE_SZIP_ARCHIVE} ${SURGE_AEC_ARCHIVE}
                      ${SURGE_ZLIB_ARCHIVE} ${CMAKE_DL_LIBS} m)

# FindHDF5 keeps the libraries of an earlier configure in the cache: a build directory first
# configured with the option off still links the shared HDF5. Say so instead of linking silently.
if(HDF5_C_LIBRARY_hdf5 AND NOT HDF5_C_LIBRARY_hdf5 MATCHES "\\.a$")
  message(WARNING "SURGE_STATIC_DEPENDENCIES is on but the cache names the shared ${HDF5_C_LIBRARY_hdf5}: "
                  "configure a fresh build directory (or delete CMakeCache.txt) to link HDF5 statically")
endif()
