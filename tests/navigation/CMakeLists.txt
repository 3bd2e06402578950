voxnav_add_test(test_navigation
  SOURCES test_actor.cpp test_connected_components.cpp test_navigable_space.cpp
          test_distance_field.cpp test_routes.cpp test_apartment_navigation.cpp test_carved_navigation.cpp
          test_label_grids.cpp
  DEPS voxnav::navigation voxnav::builders voxnav::io)
