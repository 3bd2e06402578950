voxnav_add_test(test_builders
  SOURCES test_box_script.cpp test_apartment.cpp test_floorplan.cpp test_wall_extraction.cpp test_mlstruct.cpp
    test_mesh_voxelizer.cpp test_bim_models.cpp test_wall_styles.cpp
  DEPS voxnav::builders voxnav::io voxnav::navigation)
# The office dataset: committed plans = what its generator draws; the model they build.
voxnav_add_test(test_office_dataset SOURCES test_office_dataset.cpp DEPS voxnav::builders voxnav::io voxnav_office_dataset)
