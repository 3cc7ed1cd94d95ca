# Tracking: ICP, the tracker's state machine.
file(GLOB TRACK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(track SOURCES ${TRACK_SOURCES} DEPS touchtrack::core touchtrack::scene touchtrack::detect)
