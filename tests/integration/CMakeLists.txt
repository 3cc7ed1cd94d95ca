file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
touchtrack_add_test(integration_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::eval touchtrack::io touchtrack::sim touchtrack::scene touchtrack::core)
