# The tests read PNGs back with OpenCV, so they link its codecs directly.
voxnav_add_test(test_render
  SOURCES test_image.cpp test_oblique.cpp test_plan.cpp test_gallery.cpp test_point_view.cpp
    test_range_image.cpp test_colouring.cpp test_compose.cpp
  DEPS voxnav::render opencv_core opencv_imgcodecs)
