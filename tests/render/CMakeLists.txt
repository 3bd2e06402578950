voxnav_add_test(test_render
  SOURCES test_oblique.cpp test_plan.cpp test_gallery.cpp test_point_view.cpp
    test_range_image.cpp test_colouring.cpp test_compose.cpp
  DEPS voxnav::render voxnav::io)
