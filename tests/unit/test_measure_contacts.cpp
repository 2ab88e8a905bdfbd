#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "../support.hpp"
#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/error.hpp"
#include "io/shape_file.hpp"
#include "measure/body_contacts.hpp"
#include "measure/force_distribution.hpp"

using namespace superdem;

namespace {

ContactRecord sphere_contact(int i, int j, const Vec3& normal, double normal_force,
                             const Vec3& tangential) {
  ContactRecord r;
  r.branch = Vec3::Zero();
  r.lever_i = Vec3::Zero();
  r.body_i = i;
  r.body_j = j;
  r.normal = normal.normalized();
  r.normal_force = normal_force;
  r.overlap = normal_force / 2e5;
  r.force = normal_force * r.normal + tangential;
  r.branch = 2.0 * r.normal;
  return r;
}

/// The same contact stated from the other body's side.
ContactRecord flipped(ContactRecord r) {
  std::swap(r.body_i, r.body_j);
  std::swap(r.sphere_i, r.sphere_j);
  r.normal = -r.normal;
  r.force = -r.force;
  r.branch = -r.branch;
  return r;
}


BodyContacts with_normal_forces(const std::vector<double>& forces) {
  BodyContacts bc;
  for (std::size_t k = 0; k < forces.size(); ++k) {
    BodyContact c;
    c.body_i = static_cast<int>(k);
    c.body_j = static_cast<int>(k) + 1;
    c.sphere_contacts = 1;
    c.normal = Vec3::UnitX();
    c.normal_force = forces[k];
    c.force = forces[k] * Vec3::UnitX();
    bc.pairs.push_back(c);
  }
  return bc;
}

}  // namespace

TEST(MeasureContacts, SphereContactsOfABodyPairAreOneContact) {
  const Vec3 n1 = Vec3::UnitX(), n2 = Vec3(1, 1, 0).normalized();
  const Vec3 t1(0, 0.3, 0), t2(0, 0, -0.2);
  std::vector<ContactRecord> records{
      sphere_contact(0, 1, n1, 3.0, t1),
      flipped(sphere_contact(0, 1, n2, 1.0, t2)),              // given from body 1's side
      sphere_contact(2, 1, Vec3::UnitZ(), 2.0, Vec3::Zero()),  // pair (1, 2) from 2's side
  };
  ContactRecord wall = sphere_contact(0, -1, Vec3::UnitY(), 5.0, Vec3::Zero());
  records.push_back(wall);
  const BodyContacts bc = group_body_contacts(records);
  ASSERT_EQ(bc.pairs.size(), 2u);
  EXPECT_EQ(bc.sphere_contacts, 3);
  EXPECT_EQ(bc.wall_sphere_contacts, 1);
  EXPECT_EQ(bc.sphere_contacts_per_pair, (std::vector<std::int64_t>{0, 1, 1}));

  const BodyContact& a = bc.pairs[0];
  EXPECT_EQ(a.body_i, 0);
  EXPECT_EQ(a.body_j, 1);
  EXPECT_EQ(a.sphere_contacts, 2);
  // By hand: F = 3 n1 + t1 + n2 + t2 = (3 + 1/√2, 0.3 + 1/√2, -0.2); n ∝ 3 n1 + 1 n2.
  const double h = 1.0 / std::sqrt(2.0);
  EXPECT_LT((a.force - Vec3(3 + h, 0.3 + h, -0.2)).norm(), 1e-14);
  const Vec3 n = Vec3(3 + h, h, 0) / std::sqrt((3 + h) * (3 + h) + h * h);
  EXPECT_LT((a.normal - n).norm(), 1e-14);
  EXPECT_NEAR(a.normal_force, Vec3(3 + h, 0.3 + h, -0.2).dot(n), 1e-14);

  const BodyContact& b = bc.pairs[1];
  EXPECT_EQ(b.body_i, 1);
  EXPECT_EQ(b.body_j, 2);
  EXPECT_LT((b.normal + Vec3::UnitZ()).norm(), 1e-15);  // from 2 to 1 is -z
  EXPECT_NEAR(b.normal_force, 2.0, 1e-15);
  EXPECT_LT((b.branch + 2.0 * Vec3::UnitZ()).norm(), 1e-15);
}

TEST(MeasureContacts, GroupingDoesNotDependOnRecordOrder) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  std::vector<ContactRecord> records;
  for (int k = 0; k < 60; ++k) {
    const int i = k % 5, j = (k * 7 + 1) % 6;
    if (i == j) continue;
    records.push_back(sphere_contact(i, j, Vec3(gauss(rng), gauss(rng), gauss(rng)), 1.0 + k % 3,
                                     Vec3(gauss(rng), gauss(rng), gauss(rng)) * 0.1));
  }
  const BodyContacts reference = group_body_contacts(records);
  std::shuffle(records.begin(), records.end(), rng);
  const BodyContacts shuffled = group_body_contacts(records);
  ASSERT_EQ(reference.pairs.size(), shuffled.pairs.size());
  for (std::size_t p = 0; p < reference.pairs.size(); ++p) {
    EXPECT_EQ(reference.pairs[p].body_i, shuffled.pairs[p].body_i);
    EXPECT_EQ(reference.pairs[p].body_j, shuffled.pairs[p].body_j);
    EXPECT_EQ(reference.pairs[p].sphere_contacts, shuffled.pairs[p].sphere_contacts);
    EXPECT_LT((reference.pairs[p].force - shuffled.pairs[p].force).norm(), 1e-13);
    EXPECT_LT((reference.pairs[p].normal - shuffled.pairs[p].normal).norm(), 1e-13);
  }
  records.push_back(sphere_contact(3, 3, Vec3::UnitX(), 1.0, Vec3::Zero()));
  EXPECT_THROW(group_body_contacts(records), Error);
}

TEST(MeasureContacts, ForcelessRecordsFallBackToOverlapWeights) {
  ContactRecord a = sphere_contact(0, 1, Vec3::UnitX(), 0.0, Vec3::Zero());
  ContactRecord b = sphere_contact(0, 1, Vec3::UnitY(), 0.0, Vec3::Zero());
  a.overlap = 3e-4;
  b.overlap = 1e-4;
  const BodyContacts bc = group_body_contacts({a, b});
  ASSERT_EQ(bc.pairs.size(), 1u);
  EXPECT_LT((bc.pairs[0].normal - Vec3(3, 1, 0).normalized()).norm(), 1e-14);
}

TEST(MeasureContacts, TwoClumpsFaceToFaceAreOneContactCarryingTheBodyForce) {
  const Shape s6 = scenes::builder_clump("s6_f0.95", 6.0);
  SystemState s = scenes::open_state({s6});
  const double gap = 2.0 * s6.half_extent.x() - 2e-3;  // the outermost face spheres overlap by 2e-3
  s.bodies.add(0, 0, Vec3::Zero(), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(1, 0, Vec3(gap, 0.05, -0.03), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  const Simulation sim(s, SimulationSettings{});
  const std::vector<ContactRecord> records = sim.contacts();
  const BodyContacts bc = group_body_contacts(records);
  ASSERT_EQ(bc.pairs.size(), 1u);
  const BodyContact& c = bc.pairs[0];
  EXPECT_GT(c.sphere_contacts, 1);  // a face is made of several spheres
  EXPECT_EQ(c.sphere_contacts, static_cast<int>(records.size()));
  // The force pass summed the same contacts into the bodies' forces, independently.
  EXPECT_LT((c.force - sim.state().bodies.force[0]).norm(), 1e-9 * c.force.norm());
  EXPECT_LT((c.force + sim.state().bodies.force[1]).norm(), 1e-9 * c.force.norm());
  // Body 1 is on +x: the normal from 1 to 0 is close to -x, and the force pushes 0 to -x.
  EXPECT_GT(-c.normal.x(), std::cos(5.0 * std::numbers::pi / 180.0));
  EXPECT_GT(c.normal_force, 0.0);
  EXPECT_LE(c.normal_force, c.force.norm() * (1 + 1e-12));
}

TEST(MeasureContacts, ForceDistributionOfKnownForces) {
  const ForceDistribution p = force_distribution(with_normal_forces({1.1, 2.1, 2.9, 3.9}));
  EXPECT_DOUBLE_EQ(p.mean_normal_force, 2.5);
  ASSERT_EQ(p.f.size(), 4u);
  EXPECT_DOUBLE_EQ(p.f[0], 0.44);
  EXPECT_DOUBLE_EQ(p.f[3], 1.56);
  double mean = 0.0;
  for (double f : p.f) mean += f / 4.0;
  EXPECT_NEAR(mean, 1.0, 1e-15);
  // Linear bins of 0.1 from 0 to 1.6: f = 0.44, 0.84, 1.16, 1.56 fall in bins 4, 8, 11, 15.
  ASSERT_EQ(p.linear.counts.size(), 16u);
  EXPECT_NEAR(p.linear.edges.back(), 1.6, 1e-12);
  for (int k : {4, 8, 11, 15}) {
    EXPECT_EQ(p.linear.counts[k], 1) << k;
    EXPECT_NEAR(p.linear.density[k], 1.0 / (4 * 0.1), 1e-9);
  }
  std::int64_t total = 0;
  for (auto c : p.linear.counts) total += c;
  EXPECT_EQ(total, 4);
  // Log bins at 10 per decade: 0.44 lies in [10^-0.4, 10^-0.3).
  EXPECT_NEAR(p.logarithmic.edges.front(), std::pow(10.0, -0.4), 1e-12);
  EXPECT_EQ(p.logarithmic.counts.front(), 1);
  EXPECT_EQ(p.nonpositive, 0);
}

TEST(MeasureContacts, ExponentialForcesGiveExponentialDensity) {
  // f drawn from P(f) = exp(-f) (mean 1): both histograms must follow it within their
  // counting errors, and integrate to 1.
  std::mt19937_64 rng(99);
  std::exponential_distribution<double> expo(1.0 / 50.0);  // mean 50: P(f) is scale-free in f
  std::vector<double> forces(20000);
  for (double& f : forces) f = expo(rng);
  const ForceDistribution p = force_distribution(with_normal_forces(forces));
  const double m = static_cast<double>(forces.size());
  double mean = 0.0;
  for (double f : p.f) mean += f / m;
  EXPECT_NEAR(mean, 1.0, 1e-12);
  for (const ForceHistogram* h : {&p.linear, &p.logarithmic}) {
    double integral = 0.0;
    for (std::size_t k = 0; k < h->counts.size(); ++k) {
      const double lo = h->edges[k], hi = h->edges[k + 1];
      integral += h->density[k] * (hi - lo);
      const double expected = m * (std::exp(-lo) - std::exp(-hi));  // of the sample's own mean: ~1
      if (expected < 50.0) continue;
      EXPECT_NEAR(static_cast<double>(h->counts[k]), expected,
                  5.0 * std::sqrt(expected) + 0.02 * expected)
          << "bin [" << lo << ", " << hi << ")";
    }
    EXPECT_NEAR(integral, 1.0, 1e-12);
  }
}

TEST(MeasureContacts, NonPositiveForcesStayOutOfTheLogHistogram) {
  const ForceDistribution p = force_distribution(with_normal_forces({-0.5, 2.0, 4.5}));
  EXPECT_DOUBLE_EQ(p.mean_normal_force, 2.0);
  EXPECT_EQ(p.nonpositive, 1);
  EXPECT_LT(p.linear.edges.front(), -0.25 + 1e-12);
  std::int64_t log_total = 0, linear_total = 0;
  for (auto c : p.logarithmic.counts) log_total += c;
  for (auto c : p.linear.counts) linear_total += c;
  EXPECT_EQ(log_total, 2);
  EXPECT_EQ(linear_total, 3);
  EXPECT_TRUE(force_distribution(BodyContacts{}).f.empty());
  const nlohmann::json j = p;
  EXPECT_EQ(j["f"].size(), 3u);
  EXPECT_EQ(j["mean_normal_force"].get<double>(), 2.0);
  EXPECT_EQ(j["linear"]["density"].size(), p.linear.density.size());
}
