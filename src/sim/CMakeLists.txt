crawlbench_library(sim
  SOURCES belt_contact.cpp belt_drive.cpp belt_seams.cpp catalog.cpp energy_audit.cpp friction_solver.cpp
          hull_shape.cpp joint_servo.cpp joint_stop.cpp
          physics_config.cpp robot_bodies.cpp terrain_collision.cpp
          world.cpp
  DEPS crawlbench::core crawlbench::terrain crawlbench::robot crawlbench::bullet Eigen3::Eigen)
