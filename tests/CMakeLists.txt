# GoogleTest suites under ctest; each suite carries a label (ctest -L unit|verification|invalid|golden|stability).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(surge_test_support INTERFACE)
target_include_directories(surge_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(surge_test_support INTERFACE
  SURGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SURGE_BINARY="$<TARGET_FILE:surge_cli>")
target_link_libraries(surge_test_support INTERFACE surge::surge surge_options GTest::gtest GTest::gtest_main)

# surge_add_test_suite(NAME LABEL sources...)
function(surge_add_test_suite name label)
  if(NOT ARGN)
    return()
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE surge_test_support)
  add_dependencies(${name} surge_cli)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB verification_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
file(GLOB invalid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/invalid/*.cpp)
file(GLOB golden_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.cpp)
file(GLOB stability_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/*.cpp)
surge_add_test_suite(surge_unit_tests unit ${unit_sources})
surge_add_test_suite(surge_verification_tests verification ${verification_sources})
surge_add_test_suite(surge_invalid_input_tests invalid ${invalid_sources})
surge_add_test_suite(surge_golden_tests golden ${golden_sources})
surge_add_test_suite(surge_stability_tests stability ${stability_sources})
# The streamed results.h5 tests read the file back with the HDF5 C++ API.
target_link_libraries(surge_unit_tests PRIVATE hdf5::hdf5_cpp hdf5::hdf5)
# The YAML tree test compares the loader's trees with yaml-cpp's own.
target_link_libraries(surge_unit_tests PRIVATE surge::yaml_cpp)
