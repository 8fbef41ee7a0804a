cbostm_add_test(test_core
  test_pose.cpp
  test_signature.cpp
  test_occupancy.cpp
  test_site.cpp
  test_templates.cpp
  test_classifier.cpp
)
cbostm_add_test(test_occupancy_dispatch test_occupancy_dispatch.cpp)
cbostm_add_test(test_frame_view test_frame_view.cpp)
cbostm_add_test(test_inspector test_inspector.cpp)
cbostm_add_test(test_shift_search test_shift_search.cpp)
cbostm_add_test(test_scoring_choice test_scoring_choice.cpp)
cbostm_add_test(test_reject_per_label test_reject_per_label.cpp)
cbostm_add_test(test_message_safety test_message_safety.cpp)
cbostm_add_test(test_yaml_integrity test_yaml_integrity.cpp)
cbostm_add_test(test_template_batch test_template_batch.cpp)
cbostm_add_test(test_visibility test_visibility.cpp)
cbostm_add_test(test_projection test_projection.cpp)
cbostm_add_test(test_intrinsics_estimate test_intrinsics_estimate.cpp)
