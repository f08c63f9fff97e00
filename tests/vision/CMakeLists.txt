# The camera part exists only when OpenCV was found; without it there is nothing to test here.
if(NOT TARGET gdrag_vision)
  message(STATUS "OpenCV not found: the vision tests are skipped")
  return()
endif()
gdrag_add_test(vision
  SOURCES circle_fit_test.cpp frame_source_test.cpp track_test.cpp
  DEPENDS gdrag_vision)
