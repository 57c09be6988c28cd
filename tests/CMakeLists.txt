ihm_add_test(NAME core_pose_test SOURCES core/pose_test.cc LIBS ihm::core)
ihm_add_test(NAME core_mesh_io_test SOURCES core/mesh_io_test.cc LIBS ihm::core)
ihm_add_test(NAME include_direction_test SOURCES layering/include_direction_test.cc LIBS)
