file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
touchtrack_add_test(track_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::pipeline touchtrack::track touchtrack::detect touchtrack::sim touchtrack::core)
