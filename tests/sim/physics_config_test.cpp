#include "sim/physics_config.hpp"

#include <gtest/gtest.h>

#include "sim/catalog.hpp"

namespace crawlbench::sim {
namespace {

PhysicsConfig read(const std::string& text) {
  return core::read_config_string(text, "physics.yaml", read_physics_config);
}

TEST(PhysicsConfig, Defaults) {
  PhysicsConfig c = read("{}");
  EXPECT_DOUBLE_EQ(c.dt_s, 1.0 / 500);
  EXPECT_EQ(c.solver_iterations, 50);
  EXPECT_DOUBLE_EQ(c.belt_friction, 0.8);
  EXPECT_TRUE(c.belt_model);
  EXPECT_EQ(c.solver_row_order, SolverRowOrder::kNormalsFirst);
}

TEST(PhysicsConfig, ReadsTheSolverRowOrderByName) {
  EXPECT_EQ(read("solver_row_order: interleaved\n").solver_row_order, SolverRowOrder::kInterleaved);
  EXPECT_EQ(read("solver_row_order: normals_first\n").solver_row_order,
            SolverRowOrder::kNormalsFirst);
  try {
    read("solver_row_order: random\n");
    FAIL() << "an unknown order was accepted";
  } catch (const core::ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("solver_row_order"), std::string::npos) << message;
    EXPECT_NE(message.find("interleaved"), std::string::npos) << message;  // names the choices
  }
}

TEST(PhysicsConfig, ReadsTheContactModelAndItsParameters) {
  EXPECT_EQ(read("{}").contact_model, ContactModel::kCompliant);
  EXPECT_EQ(read("contact_model: rigid\n").contact_model, ContactModel::kRigid);
  EXPECT_TRUE(read("contact_model: rigid\n").split_impulse);
  const PhysicsConfig c = read(
      "contact_model: compliant\ncontact_stiffness_N_per_m: 2e5\n"
      "contact_damping_N_s_per_m: 500\nbelt_slip_damping_N_s_per_m: 8000\n");
  EXPECT_EQ(c.contact_model, ContactModel::kCompliant);
  EXPECT_DOUBLE_EQ(c.contact_stiffness_N_per_m, 2e5);
  EXPECT_DOUBLE_EQ(c.contact_damping_N_s_per_m, 500);
  EXPECT_DOUBLE_EQ(c.belt_slip_damping_N_s_per_m, 8000);
  EXPECT_FALSE(c.split_impulse) << "the springs correct penetration";
  auto error_of = [](const std::string& text) {
    try {
      read(text);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string rigid_with_spring =
      error_of("contact_model: rigid\ncontact_stiffness_N_per_m: 1e5\n");
  EXPECT_NE(rigid_with_spring.find("contact_model: compliant only"), std::string::npos)
      << rigid_with_spring;
  const std::string split = error_of("contact_model: compliant\nsplit_impulse: true\n");
  EXPECT_NE(split.find("split_impulse"), std::string::npos) << split;
  const std::string zero = error_of("contact_model: compliant\ncontact_stiffness_N_per_m: 0\n");
  EXPECT_NE(zero.find("contact_stiffness_N_per_m"), std::string::npos) << zero;
  const std::string unknown = error_of("contact_model: soft\n");
  EXPECT_NE(unknown.find("compliant"), std::string::npos) << unknown;  // names the choices
}

TEST(PhysicsConfig, ReadsAndChecksRanges) {
  PhysicsConfig c = read("dt_s: 0.002\nbelt_friction: 1.0\nsolver_iterations: 20\n");
  EXPECT_DOUBLE_EQ(c.dt_s, 0.002);
  EXPECT_DOUBLE_EQ(c.belt_friction, 1.0);
  EXPECT_EQ(c.solver_iterations, 20);
  EXPECT_THROW(read("dt_s: 0\n"), core::ConfigError);
  EXPECT_THROW(read("dt_s: 0.1\n"), core::ConfigError);
  EXPECT_THROW(read("erp: 2\n"), core::ConfigError);
  EXPECT_THROW(read("solver_iterations: 0\n"), core::ConfigError);
  EXPECT_THROW(read("belt_fricton: 0.8\n"), core::ConfigError);
}

TEST(SimCatalog, ListsTheContactParts) {
  const core::Catalog c = catalog();
  int parts = 0;
  for (const auto& e : c) parts += e.category == "contact part";
  EXPECT_EQ(parts, 5);
}

}  // namespace
}  // namespace crawlbench::sim
