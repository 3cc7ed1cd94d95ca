# Tests of the touchtrack binary itself: exit codes and the one-line messages it prints.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)  # the OSC receiver of track_events_cli_test
touchtrack_add_test(apps_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::io touchtrack::core nlohmann_json::nlohmann_json
                    PkgConfig::LIBLO)
target_compile_definitions(apps_tests PRIVATE TOUCHTRACK_EXECUTABLE="$<TARGET_FILE:touchtrack>")
add_dependencies(apps_tests touchtrack)
