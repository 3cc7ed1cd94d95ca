# The web viewer: its server (GoogleTest, cpp-httplib's client) and the page in a real
# browser (viewer.test.mjs: playwright-core from web/node_modules driving Debian's Chromium).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_CLIENT REQUIRED IMPORTED_TARGET cpp-httplib)
touchtrack_add_test(web_tests SOURCES viewer_server_test.cpp LABELS web
                    DEPS touchtrack::web touchtrack::core PkgConfig::HTTPLIB_CLIENT nlohmann_json::nlohmann_json)

# Skipped (exit code 77) when node, /usr/bin/chromium or web/node_modules is missing.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME web.viewer_in_chromium
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.mjs
                   --touchtrack $<TARGET_FILE:touchtrack> --web ${PROJECT_SOURCE_DIR}/web
                   --out ${CMAKE_CURRENT_BINARY_DIR}/web-artifacts)
  set_tests_properties(web.viewer_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS "web;browser")
else()
  add_test(NAME web.viewer_in_chromium COMMAND ${CMAKE_COMMAND} -E echo "SKIP: node is not installed")
  set_tests_properties(web.viewer_in_chromium PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()
