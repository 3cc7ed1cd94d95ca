# Model readers (model_*.cpp, ply_*, stl_*, obj_*) and sequence readers/writers (sequence_*, bop_*, tum_*).
find_package(ZLIB REQUIRED)
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(io
  SOURCES ${IO_SOURCES}
  DEPS touchtrack::core touchtrack::scene
  PRIVATE_DEPS opencv_core opencv_imgcodecs opencv_imgproc assimp::assimp nlohmann_json::nlohmann_json ZLIB::ZLIB)

# Live cameras (live_camera.cpp), each compiled in where its Debian package is installed:
# OpenNI2 (libopenni2-dev) and libfreenect (libfreenect-dev, with its synchronous wrapper).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENNI2 QUIET IMPORTED_TARGET libopenni2)
pkg_check_modules(FREENECT QUIET IMPORTED_TARGET libfreenect)
find_library(FREENECT_SYNC_LIBRARY freenect_sync)
if(OPENNI2_FOUND)
  target_link_libraries(touchtrack_io PRIVATE PkgConfig::OPENNI2)
  target_compile_definitions(touchtrack_io PRIVATE TOUCHTRACK_HAVE_OPENNI2=1)
  message(STATUS "io: live cameras through OpenNI2 ${OPENNI2_VERSION}")
else()
  message(STATUS "io: no OpenNI2 (apt-get install libopenni2-dev for openni2:// cameras)")
endif()
if(FREENECT_FOUND AND FREENECT_SYNC_LIBRARY)
  target_link_libraries(touchtrack_io PRIVATE PkgConfig::FREENECT ${FREENECT_SYNC_LIBRARY})
  target_compile_definitions(touchtrack_io PRIVATE TOUCHTRACK_HAVE_FREENECT=1)
  message(STATUS "io: live cameras through libfreenect ${FREENECT_VERSION}")
else()
  message(STATUS "io: no libfreenect (apt-get install libfreenect-dev for freenect:// cameras)")
endif()
