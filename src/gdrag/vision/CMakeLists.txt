# Camera tracking needs OpenCV, which is optional at build time: without it this part is not
# built and `gdrag track` / `gdrag synth-frames` say how to install it. GDRAG_HAVE_OPENCV reaches
# every target that links the part (the CLI among them).
if(NOT OpenCV_FOUND)
  return()
endif()
gdrag_add_part(vision
  SOURCES frame_source.cpp circle_fit.cpp tracker.cpp track_output.cpp overlay.cpp
          frame_renderer.cpp synthetic_frames.cpp png_output.cpp
  DEPENDS gdrag_io ${OpenCV_LIBS})
target_include_directories(gdrag_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(gdrag_vision PUBLIC GDRAG_HAVE_OPENCV=1)
