# One benchmark program of our *_bench.cpp files, and the peers' (peer_*_bench.cpp) where
# their libraries are installed. Peers are never linked into touchtrack itself.
find_package(benchmark REQUIRED)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
list(FILTER BENCH_SOURCES EXCLUDE REGEX "/peer_[^/]*$")
add_executable(touchtrack_bench ${BENCH_SOURCES} bench_scenes.cpp)
target_link_libraries(touchtrack_bench PRIVATE touchtrack::track touchtrack::detect touchtrack::eval touchtrack::io touchtrack::scene touchtrack::sim touchtrack::core benchmark::benchmark_main)
target_compile_definitions(touchtrack_bench PRIVATE TOUCHTRACK_SHARED_DATA_DIR="${TOUCHTRACK_SHARED_DATA_DIR}")
touchtrack_configure_target(touchtrack_bench)
target_link_libraries(touchtrack_bench PRIVATE touchtrack::touch touchtrack::output)  # touch_bench.cpp, event_latency_bench.cpp

# The soak run (pipeline_soak.cpp): frames through the whole loop, resident memory, threads
# and files watched; CTest runs it over 10,000 frames (label soak).
add_executable(touchtrack_soak pipeline_soak.cpp)
target_link_libraries(touchtrack_soak PRIVATE touchtrack::pipeline touchtrack::sim touchtrack::core)
touchtrack_configure_target(touchtrack_soak)
if(TOUCHTRACK_BUILD_TESTS)
  add_test(NAME pipeline_soak_10k COMMAND touchtrack_soak --frames 10000)
  set_tests_properties(pipeline_soak_10k PROPERTIES LABELS "soak;study" TIMEOUT 900)
endif()

# OpenCV contrib's rgbd module (libopencv-contrib-dev): depthTo3d and RgbdNormals.
find_package(OpenCV QUIET COMPONENTS rgbd)
if(OpenCV_rgbd_FOUND OR TARGET opencv_rgbd)
  target_sources(touchtrack_bench PRIVATE peer_opencv_rgbd_bench.cpp)
  target_link_libraries(touchtrack_bench PRIVATE opencv_rgbd opencv_core)
  message(STATUS "bench: peer OpenCV rgbd found")
else()
  message(STATUS "bench: peer OpenCV rgbd not found (apt-get install libopencv-contrib-dev to compare)")
endif()

# Peer 6DoF detectors (issue 4), only with -DTOUCHTRACK_PEERS=ON: touchtrack_peer_bench runs
# OpenCV contrib's ppf_match_3d, Open3D's FPFH + RANSAC registration and PCL's ObjRecRANSAC
# beside our Detector on the same simulated scenes (peer_detect_*_bench.cpp). A separate
# program: touchtrack_bench and touchtrack itself never link these libraries.
option(TOUCHTRACK_PEERS "Build touchtrack_peer_bench (needs libopencv-contrib-dev, libopen3d-dev, libpcl-dev)" OFF)
if(TOUCHTRACK_PEERS)
  find_package(OpenCV 4 QUIET COMPONENTS core surface_matching)
  if(NOT TARGET opencv_surface_matching)
    message(FATAL_ERROR "TOUCHTRACK_PEERS: OpenCV's surface_matching (ppf_match_3d) not found; apt-get install libopencv-contrib-dev")
  endif()
  find_package(Open3D QUIET)
  if(NOT TARGET Open3D::Open3D)
    message(FATAL_ERROR "TOUCHTRACK_PEERS: Open3D not found; apt-get install libopen3d-dev")
  endif()
  # PCL's io module looks for VTK (optional), whose Debian config then needs MPI's CMake
  # files (not installed without recommends): recognition needs neither.
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
  find_package(PCL 1.10 QUIET COMPONENTS common recognition registration)
  if(NOT PCL_FOUND)
    message(FATAL_ERROR "TOUCHTRACK_PEERS: PCL's recognition or registration module not found; apt-get install libpcl-dev")
  endif()
  # Peer ICPs (issue 5): PCL's and Open3D's ICP beside our RunIcp on the same tracking frames,
  # crops and templates (peer_track_*_bench.cpp).
  file(GLOB PEER_DETECT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/peer_detect_*_bench.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/peer_track_*_bench.cpp)
  add_executable(touchtrack_peer_bench ${PEER_DETECT_SOURCES})
  target_include_directories(touchtrack_peer_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(touchtrack_peer_bench PRIVATE touchtrack::track touchtrack::detect touchtrack::eval touchtrack::scene touchtrack::sim
                        touchtrack::core benchmark::benchmark_main opencv_surface_matching opencv_core Open3D::Open3D
                        ${PCL_LIBRARIES})
  touchtrack_configure_target(touchtrack_peer_bench)
  # GCC 12 reports Eigen's umeyama, as PCL's headers instantiate it, out of bounds (a false
  # positive inside system headers that -isystem does not silence).
  set_source_files_properties(peer_detect_pcl_orr_bench.cpp peer_track_pcl_bench.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
  message(STATUS "bench: touchtrack_peer_bench with OpenCV ${OpenCV_VERSION}, Open3D ${Open3D_VERSION}, PCL ${PCL_VERSION}")
endif()
