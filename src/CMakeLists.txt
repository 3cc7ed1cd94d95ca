# Modules, lowest first: each depends only on those above it.
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(detect)
add_subdirectory(track)
add_subdirectory(pipeline)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(eval)
