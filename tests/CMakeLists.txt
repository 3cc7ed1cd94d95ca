find_package(GTest REQUIRED)
include(GoogleTest)

# Paths come from CMake, not the working directory (CONVENTIONS.md §14). Test fixtures
# are written by the tests themselves, under the build tree (testing::ScratchDir).

# touchtrack_add_test(<name> SOURCES... DEPS... [LABELS...] [TIMEOUT s]): one GoogleTest
# program, its tests registered with CTest (300 s each unless TIMEOUT says otherwise).
function(touchtrack_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TOUCHTRACK_DATA_DIR="${TOUCHTRACK_DATA_DIR}"
    TOUCHTRACK_SHARED_DATA_DIR="${TOUCHTRACK_SHARED_DATA_DIR}"
    TOUCHTRACK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  touchtrack_configure_target(${name})
  if(ARG_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(detect)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(track)
add_subdirectory(touch)
add_subdirectory(interpret)
add_subdirectory(output)
add_subdirectory(eval)
add_subdirectory(integration)
add_subdirectory(apps)
add_subdirectory(web)
