curvify_add_test(NAME curvify_scene_tests SOURCES scene_test.cpp curved_space_test.cpp node_tree_test.cpp LIBS curvify::scene)
