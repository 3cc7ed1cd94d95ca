file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER TEST_SOURCES EXCLUDE REGEX "_report_test\\.cpp$")
set(TOUCH_TEST_DEPS touchtrack::touch touchtrack::detect touchtrack::sim touchtrack::scene touchtrack::core)
touchtrack_add_test(touch_tests SOURCES ${TEST_SOURCES} DEPS ${TOUCH_TEST_DEPS})
# The bigger study for the report (2 participants x 4 conditions x 3 touches, both detectors): minutes.
touchtrack_add_test(touch_study_tests SOURCES touch_study_report_test.cpp DEPS ${TOUCH_TEST_DEPS} LABELS study TIMEOUT 1800)
