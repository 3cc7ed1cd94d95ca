find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
touchtrack_add_test(output_tests SOURCES ${TEST_SOURCES}
                    DEPS touchtrack::output touchtrack::core PkgConfig::LIBLO nlohmann_json::nlohmann_json)
