# libFuzzer targets, one per reader (docs/fuzzing.md). scripts/fuzz.sh configures this build:
# clang, TOUCHTRACK_BUILD_FUZZ=ON and TOUCHTRACK_SANITIZE=ON. Every touchtrack library is then
# compiled with -fsanitize=fuzzer-no-link,address,undefined and each fuzzer is linked with
# -fsanitize=fuzzer (libFuzzer's main).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TOUCHTRACK_BUILD_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT TOUCHTRACK_SANITIZE)
  message(FATAL_ERROR "TOUCHTRACK_BUILD_FUZZ needs -DTOUCHTRACK_SANITIZE=ON (the fuzzers run under ASan and UBSan)")
endif()

# Coverage instrumentation for our own libraries (the sanitizers come from TOUCHTRACK_SANITIZE).
foreach(module core scene detect track touch interpret pipeline output io sim eval)
  target_compile_options(touchtrack_${module} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# touchtrack_add_fuzzer(<name> DEPS...): the program <name>_fuzzer from <name>_fuzzer.cpp.
function(touchtrack_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target ${name}_fuzzer)
  add_executable(${target} ${name}_fuzzer.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_SOURCE_DIR}/apps)
  touchtrack_configure_target(${target})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY TOUCHTRACK_FUZZERS ${target})
endfunction()

touchtrack_add_fuzzer(ply DEPS touchtrack::io)
touchtrack_add_fuzzer(stl DEPS touchtrack::io)
touchtrack_add_fuzzer(obj DEPS touchtrack::io)
touchtrack_add_fuzzer(zone_file DEPS touchtrack::io)
touchtrack_add_fuzzer(touch_truth DEPS touchtrack::eval)
touchtrack_add_fuzzer(action_map DEPS touchtrack::interpret)
# The stages' Params structs and the setters are header-only: no stage library is linked.
touchtrack_add_fuzzer(params DEPS touchtrack::core)
touchtrack_add_fuzzer(track_touches DEPS touchtrack::eval)
touchtrack_add_fuzzer(trajectory DEPS touchtrack::io)
touchtrack_add_fuzzer(bop_scene DEPS touchtrack::io)
touchtrack_add_fuzzer(tum_sequence DEPS touchtrack::io)
touchtrack_add_fuzzer(image DEPS touchtrack::io opencv_core opencv_imgcodecs)
touchtrack_add_fuzzer(prepared_model DEPS touchtrack::detect)

get_property(fuzzers GLOBAL PROPERTY TOUCHTRACK_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})
