file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
touchtrack_add_test(detect_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::detect touchtrack::eval touchtrack::sim touchtrack::scene touchtrack::core)
