# Touch: the crop rasteriser, our touch detector and the thesis', touch events.
file(GLOB TOUCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(touch SOURCES ${TOUCH_SOURCES} DEPS touchtrack::core touchtrack::scene touchtrack::detect)
