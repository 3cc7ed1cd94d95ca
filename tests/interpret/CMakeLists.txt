file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
touchtrack_add_test(interpret_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::interpret touchtrack::core)
