# voxnav::render: pictures of models, fields and routes (oblique views, plan cuts, height maps).
# OpenCV (text, anti-aliased lines, PNG) is used only by src/opencv_backend.cpp and linked PRIVATE.
voxnav_add_module(render
  SOURCES
    src/colouring.cpp
    src/image.cpp
    src/layout.cpp
    src/oblique.cpp
    src/opencv_backend.cpp
    src/plan.cpp
  PUBLIC_DEPS voxnav::core
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs)
