# voxnav::render: pictures of models, fields and routes (oblique views, plan cuts, height maps).
# render returns Images (core/image.h) and never opens a file: io writes them (io/image_file.h).
# OpenCV (text, anti-aliased lines) is used only by src/opencv_backend.cpp, linked PRIVATE (core
# and imgproc; no codecs). render depends on sensor for RangeImage.
voxnav_add_module(render
  SOURCES
    src/chart.cpp
    src/colouring.cpp
    src/compose.cpp
    src/layout.cpp
    src/oblique.cpp
    src/opencv_backend.cpp
    src/plan.cpp
    src/point_view.cpp
    src/range_image.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS opencv_core opencv_imgproc)
