crawlbench_test(world_test SOURCES world_test.cpp DEPS crawlbench::sim LABEL integration)

crawlbench_test(climb_test SOURCES climb_test.cpp DEPS crawlbench::sim LABEL integration)
crawlbench_test(determinism_test SOURCES determinism_test.cpp DEPS crawlbench::sim Threads::Threads LABEL integration)
crawlbench_test(convergence_study_test SOURCES convergence_study_test.cpp DEPS crawlbench::sim LABEL slow)
crawlbench_test(physics_config_test SOURCES physics_config_test.cpp DEPS crawlbench::sim LABEL unit)
crawlbench_test(energy_audit_test SOURCES energy_audit_test.cpp DEPS crawlbench::sim LABEL integration)
crawlbench_test(belt_contact_test SOURCES belt_contact_test.cpp DEPS crawlbench::sim LABEL unit)
crawlbench_test(joint_stop_test SOURCES joint_stop_test.cpp DEPS crawlbench::sim LABEL unit)
