rall_add_test(test_core_geometry test_pose2.cpp test_scan_fault.cpp LIBS rall_core)
rall_add_test(test_core_map_info test_map_pixels.cpp test_map_json.cpp test_map_image.cpp
              LIBS rall_core)
rall_add_test(test_core_map_crop test_map_crop.cpp LIBS rall_core)
rall_add_test(test_core_real_maps test_real_map_conventions.cpp LIBS rall_core)
rall_add_test(test_core_embed test_embed_golden.cpp LIBS rall_core_nn)
rall_add_test(test_core_formats test_model_config.cpp test_safetensors_npy.cpp LIBS rall_core)
rall_add_test(test_core_rall_net test_rall_net.cpp LIBS rall_core_nn)
rall_add_test(test_core_inference_net test_inference_net.cpp LIBS rall_core_nn)
rall_add_test(test_core_onednn_unet test_onednn_unet.cpp LIBS rall_core_nn)
target_precompile_headers(test_core_rall_net PRIVATE <torch/torch.h>)
rall_add_test(test_core_offset_recovery test_offset_recovery.cpp LIBS rall_core_nn)
target_precompile_headers(test_core_offset_recovery REUSE_FROM test_core_rall_net)
rall_add_test(test_core_cost_volume test_cost_volume.cpp test_cost_volume_inputs.cpp LIBS rall_core_nn)
rall_add_test(test_core_odometry test_radar_odometry.cpp test_odometry_parts.cpp test_odometry_state.cpp
              test_odometry_guards.cpp
              LIBS rall_core rall_datasets)
rall_add_test(test_core_kalman test_kalman_filter.cpp LIBS rall_core_nn)
target_precompile_headers(test_core_kalman REUSE_FROM test_core_rall_net)
rall_add_test(test_core_particle_filter test_particle_filter.cpp test_particle_filter_inputs.cpp LIBS rall_core)
rall_add_test(test_core_training test_training.cpp LIBS rall_core_nn)
target_precompile_headers(test_core_training REUSE_FROM test_core_rall_net)
rall_add_test(test_core_pose_tracker test_pose_tracker.cpp test_track_resume.cpp test_lost_track.cpp
              LIBS rall_core_nn)
