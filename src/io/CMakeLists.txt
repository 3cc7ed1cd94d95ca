# Model readers (model_*.cpp, ply_*, stl_*, obj_*) and sequence readers/writers (sequence_*, bop_*, tum_*).
find_package(ZLIB REQUIRED)
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
touchtrack_add_library(io
  SOURCES ${IO_SOURCES}
  DEPS touchtrack::core touchtrack::scene
  PRIVATE_DEPS opencv_core opencv_imgcodecs opencv_imgproc assimp::assimp nlohmann_json::nlohmann_json ZLIB::ZLIB)
