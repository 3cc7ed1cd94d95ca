file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER TEST_SOURCES EXCLUDE REGEX "/detect_study_test\\.cpp$")
touchtrack_add_test(detect_tests SOURCES ${TEST_SOURCES} DEPS touchtrack::detect touchtrack::eval touchtrack::sim touchtrack::scene touchtrack::core)
# The 300-scene study (label "study"): in the release preset's suite, not in asan's.
touchtrack_add_test(detect_study_tests SOURCES detect_study_test.cpp
  DEPS touchtrack::detect touchtrack::eval touchtrack::sim touchtrack::scene touchtrack::core LABELS study TIMEOUT 3600)
