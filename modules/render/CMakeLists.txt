# voxnav::render: pictures of models, fields and routes (oblique views, plan cuts, height maps).
# OpenCV (text, anti-aliased lines, PNG) is used only by src/opencv_backend.cpp, and for the 16-bit
# range PNGs by src/range_image.cpp; linked PRIVATE. render depends on sensor for RangeImage.
voxnav_add_module(render
  SOURCES
    src/colouring.cpp
    src/compose.cpp
    src/image.cpp
    src/layout.cpp
    src/oblique.cpp
    src/opencv_backend.cpp
    src/plan.cpp
    src/point_view.cpp
    src/range_image.cpp
  PUBLIC_DEPS voxnav::core voxnav::sensor
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs)
