# Gestures and actions from tracked poses and touches (issue 7).
file(GLOB INTERPRET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(interpret SOURCES ${INTERPRET_SOURCES} DEPS touchtrack::core touchtrack::scene touchtrack::touch
                       PRIVATE_DEPS nlohmann_json::nlohmann_json)
