file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# touchtrack::sim: the shipped zone files are checked against the touch study's layouts.
touchtrack_add_test(io_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::io touchtrack::scene touchtrack::core
  touchtrack::sim nlohmann_json::nlohmann_json)
# The sequence tests write their image fixtures with io's private codec.
target_include_directories(io_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
