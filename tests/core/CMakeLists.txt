rall_add_test(test_core_geometry test_pose2.cpp LIBS rall_core)
rall_add_test(test_core_map_info test_map_pixels.cpp test_map_json.cpp test_map_image.cpp
              LIBS rall_core)
rall_add_test(test_core_map_crop test_map_crop.cpp LIBS rall_core)
rall_add_test(test_core_real_maps test_real_map_conventions.cpp LIBS rall_core)
rall_add_test(test_core_embed test_embed_golden.cpp LIBS rall_core_nn)
