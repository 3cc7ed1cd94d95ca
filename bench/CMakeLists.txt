# One benchmark program of our *_bench.cpp files, and the peers' (peer_*_bench.cpp) where
# their libraries are installed. Peers are never linked into touchtrack itself.
find_package(benchmark REQUIRED)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
list(FILTER BENCH_SOURCES EXCLUDE REGEX "/peer_[^/]*$")
add_executable(touchtrack_bench ${BENCH_SOURCES} bench_scenes.cpp)
target_link_libraries(touchtrack_bench PRIVATE touchtrack::track touchtrack::detect touchtrack::eval touchtrack::io touchtrack::scene touchtrack::sim touchtrack::core benchmark::benchmark_main)
target_compile_definitions(touchtrack_bench PRIVATE TOUCHTRACK_SHARED_DATA_DIR="${TOUCHTRACK_SHARED_DATA_DIR}")
touchtrack_configure_target(touchtrack_bench)

# OpenCV contrib's rgbd module (libopencv-contrib-dev): depthTo3d and RgbdNormals.
find_package(OpenCV QUIET COMPONENTS rgbd)
if(OpenCV_rgbd_FOUND OR TARGET opencv_rgbd)
  target_sources(touchtrack_bench PRIVATE peer_opencv_rgbd_bench.cpp)
  target_link_libraries(touchtrack_bench PRIVATE opencv_rgbd opencv_core)
  message(STATUS "bench: peer OpenCV rgbd found")
else()
  message(STATUS "bench: peer OpenCV rgbd not found (apt-get install libopencv-contrib-dev to compare)")
endif()
