// Case files: every key validated, errors name the JSON path; defaults resolved as documented.
#include <gtest/gtest.h>

#include "io/case_config.hpp"
#include "io/error.hpp"

using namespace superdem;

namespace {

nlohmann::json good_case() {
  return {{"name", "t"},
          {"shapes", {{{"name", "ball"}, {"sphere", 1.0}}}},
          {"bodies", {{{"shape", "ball"}, {"count", 20}}}},
          {"box", {{"packing_fraction", 0.1}}},
          {"contact", {{"mu", 0.3}}},
          {"steps", 10}};
}

std::string error_of(const nlohmann::json& j) {
  try {
    read_case(j, ".");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseConfig, DefaultsFollowPhysicsMd) {
  const CaseConfig c = read_case(good_case(), ".");
  EXPECT_EQ(c.settings.contact.kn, 2e5);
  EXPECT_EQ(c.settings.contact.kt, 1e5);
  EXPECT_EQ(c.settings.contact.gamma_n, 33.5);
  EXPECT_EQ(c.settings.contact.gamma_t, 16.75);
  // dt = t_c / 50 of the lightest pair: two unit spheres, m_eff = 2 pi / 3.
  const double m_eff = 2.0 * M_PI / 3.0;
  const double tc = M_PI / std::sqrt(2e5 / m_eff - 33.5 * 33.5 / 4);
  EXPECT_NEAR(c.settings.dt, tc / 50, 1e-15);
  const SystemState s = initial_state(c);
  EXPECT_EQ(s.bodies.size(), 20u);
  EXPECT_NEAR(total_body_volume(s) / s.box.volume(), 0.1, 1e-12);
}

TEST(CaseConfig, EveryBadKeyIsNamedByItsPath) {
  auto with = [](auto&& edit) {
    nlohmann::json j = good_case();
    edit(j);
    return error_of(j);
  };
  EXPECT_EQ(with([](auto&) {}), "");
  EXPECT_NE(with([](auto& j) { j["contact"]["mu"] = -0.1; }).find("/contact/mu"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["contact"]["mu"] = "high"; }).find("/contact/mu: expected a number"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["contact"]["mus"] = 0.1; }).find("/contact/mus: unknown key"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["stepz"] = 3; }).find("/stepz: unknown key"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["bodies"][0]["shape"] = "cube"; }).find("/bodies/0/shape"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["bodies"][0]["count"] = 0; }).find("/bodies/0/count"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["shapes"][0]["file"] = "/no/such.txt"; j["shapes"][0].erase("sphere"); })
                .find("/no/such.txt"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) { j["duration"] = 1.0; }).find("/steps: give only one of \"steps\" and \"duration\""),
            std::string::npos);
  EXPECT_NE(with([](auto& j) { j.erase("steps"); }).find("/steps: give \"steps\" or \"duration\" (or a \"protocol\""),
            std::string::npos);
  EXPECT_NE(with([](auto& j) { j["protocol"] = {{"type", "packing"}, {"target_presure", 1e-4}}; })
                .find("/protocol/target_presure: unknown key"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) { j["protocol"] = {{"target_pressure", 1e-4}}; }).find("/protocol/type: missing"),
            std::string::npos);
  EXPECT_NE(with([](auto& j) { j["protocol"] = {{"type", "tumble"}}; }).find("/protocol/type"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["box"]["size"] = {10, 10}; }).find("/box"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["rotation"] = "euler"; }).find("/rotation"), std::string::npos);
  EXPECT_NE(with([](auto& j) { j["shapes"].push_back({{"name", "ball"}, {"sphere", 2.0}}); }).find("duplicate shape name"),
            std::string::npos);
}

TEST(CaseConfig, DigestIgnoresRunLengthButNotPhysics) {
  nlohmann::json a = good_case(), b = good_case(), c = good_case();
  b["steps"] = 1000;
  c["contact"]["mu"] = 0.31;
  EXPECT_EQ(case_digest(read_case(a, ".")), case_digest(read_case(b, ".")));
  EXPECT_NE(case_digest(read_case(a, ".")), case_digest(read_case(c, ".")));
}
