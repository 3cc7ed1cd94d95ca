# One benchmark program; every *_bench.cpp in this folder is part of it.
find_package(benchmark REQUIRED)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(touchtrack_bench ${BENCH_SOURCES})
target_link_libraries(touchtrack_bench PRIVATE touchtrack::io touchtrack::scene touchtrack::core benchmark::benchmark_main)
target_compile_definitions(touchtrack_bench PRIVATE TOUCHTRACK_SHARED_DATA_DIR="${TOUCHTRACK_SHARED_DATA_DIR}")
touchtrack_configure_target(touchtrack_bench)
