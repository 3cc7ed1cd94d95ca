# The frame loop: every object's tracker on each frame, touch on the objects with zones, gestures, per-stage timings.
touchtrack_add_library(pipeline
  SOURCES pipeline.cpp
  DEPS touchtrack::core touchtrack::scene touchtrack::detect touchtrack::track touchtrack::touch touchtrack::interpret)
