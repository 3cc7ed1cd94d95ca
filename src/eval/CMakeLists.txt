# Evaluation against ground truth: absolute orientation, the thesis' error tables, ADD/ADD-S.
file(GLOB EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(eval SOURCES ${EVAL_SOURCES} DEPS touchtrack::core touchtrack::io
  PRIVATE_DEPS touchtrack::scene nlohmann_json::nlohmann_json)
