# Flags for touchtrack's own targets only (targets, not global flags).

# touchtrack_configure_target(<target>): warnings (as errors when TOUCHTRACK_WERROR) and sanitizers.
function(touchtrack_configure_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(TOUCHTRACK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(TOUCHTRACK_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                           -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# touchtrack_add_library(<module> SOURCES... DEPS...): the static library touchtrack_<module>.
function(touchtrack_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target touchtrack_${module})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(touchtrack::${module} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include
                             PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  touchtrack_configure_target(${target})
endfunction()
