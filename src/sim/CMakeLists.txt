# Procedural objects, the renderer and the sensor model (every *.cpp here).
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(sim SOURCES ${SIM_SOURCES} DEPS touchtrack::core touchtrack::io touchtrack::interpret PRIVATE_DEPS nlohmann_json::nlohmann_json)
