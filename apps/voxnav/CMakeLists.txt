add_executable(voxnav main.cpp)
