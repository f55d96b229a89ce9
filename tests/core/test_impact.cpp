// The impact laws (core/src/impact/impact.hpp): crushing contact and DCP
// anchorage, each against its formula and its physical bounds.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "../../core/src/impact/impact.hpp"

namespace derail::impact {
namespace {

constexpr double kFck = 50e6;          // C50/60 [Pa]
constexpr double kRadius = 0.43;       // study wagon wheel [m]
constexpr double kWidth = 0.135;       // wheel tread width [m]

double concrete_steel_modulus() { return effective_modulus(210e9, 0.3, 37e9, 0.2); }

TEST(Crushing, EffectiveModulusAndStiffnessFollowTheirFormulas) {
  const double e = concrete_steel_modulus();
  EXPECT_NEAR(e, 1.0 / ((1 - 0.09) / 210e9 + (1 - 0.04) / 37e9), 1e-3);
  EXPECT_DOUBLE_EQ(elastic_stiffness(e, kWidth), std::numbers::pi / 4 * e * kWidth);
}

TEST(Crushing, AreaGrowsWithDepthAsTheGeometrySays) {
  const ContactShape edge{ContactShape::Kind::edge, kWidth, 0};
  const ContactShape rim{ContactShape::Kind::curved_face, kWidth, kRadius};
  EXPECT_DOUBLE_EQ(contact_area(edge, 0.004), 2 * kWidth * 0.004);
  EXPECT_DOUBLE_EQ(contact_area(rim, 0.004), 2 * kWidth * std::sqrt(2 * kRadius * 0.004));
  EXPECT_EQ(contact_area(edge, -0.001), 0.0);
  EXPECT_TRUE(std::isinf(contact_area({ContactShape::Kind::flat, kWidth, 0}, 0.001)));
  // A flat face bears on the faces' overlap, whatever the depth.
  EXPECT_DOUBLE_EQ(contact_area({ContactShape::Kind::flat, kWidth, 0, 0.02}, 0.001), 0.02);
  EXPECT_DOUBLE_EQ(contact_area({ContactShape::Kind::flat, kWidth, 0, 0.02}, 0.01), 0.02);
}

// A wheel pressed into a sleeper's edge and let go, as in a drop: the force
// never exceeds the crushing limit over the contact area, the indentation
// stays, and the work given back on unloading is less than the work done.
TEST(Crushing, LoadingPastTheLimitCrushesAndUnloadingGivesBackLess) {
  const ContactShape edge{ContactShape::Kind::edge, kWidth, 0};
  const double k = elastic_stiffness(concrete_steel_modulus(), kWidth);
  CrushingState st;
  double work_in = 0, work_out = 0, previous_force = 0, previous_depth = 0;
  const int steps = 2000;
  for (int i = 1; i <= steps; ++i) {  // load to 10 mm
    const double d = 0.010 * i / steps;
    const double f = crushing_force(edge, d, k, kFck, st);
    EXPECT_LE(f, kFck * contact_area(edge, d) * (1 + 1e-12)) << "at " << d << " m";
    work_in += 0.5 * (f + previous_force) * (d - previous_depth);
    previous_force = f, previous_depth = d;
  }
  const double peak = previous_force;
  const double kept = st.permanent;
  std::printf("[ measured ] edge 10 mm: peak %.0f kN, dent %.3f mm, crushing work %.1f J\n", peak / 1e3,
              kept * 1e3, st.dissipated);
  EXPECT_NEAR(peak, kFck * 2 * kWidth * 0.010, 1.0);
  EXPECT_GT(kept, 0.0099);  // nearly all of it is permanent: the elastic part is hundredths of a mm
  for (int i = 1; i <= steps; ++i) {  // unload to 0
    const double d = 0.010 * (steps - i) / steps;
    const double f = crushing_force(edge, d, k, kFck, st);
    work_out += 0.5 * (f + previous_force) * (previous_depth - d);
    previous_force = f, previous_depth = d;
  }
  EXPECT_EQ(st.permanent, kept);          // the dent is kept
  EXPECT_EQ(crushing_force(edge, kept, k, kFck, st), 0.0);  // clear of the dent at its depth
  EXPECT_LT(work_out, 0.01 * work_in);    // unloading is elastic, far stiffer than crushing
  // The law counts each crushing increment at its end force, the test by
  // trapezoids: they differ by at most the peak force times one depth step.
  EXPECT_NEAR(st.dissipated, work_in - work_out, peak * 0.010 / steps);
  // Reloading is elastic up to the force it was crushed at.
  CrushingState again = st;
  const double f_re = crushing_force(edge, kept + 0.5 * peak / k, k, kFck, again);
  EXPECT_NEAR(f_re, 0.5 * peak, 1e-6 * peak);
  EXPECT_EQ(again.permanent, kept);
}

TEST(Crushing, AFlatFaceIsElasticUpToTheStrengthOverTheOverlap) {
  // 0.02 m^2 of overlap: elastic below f_ck A, then it crushes at f_ck A,
  // the part sinking on, and unloads elastically from the dent.
  const ContactShape flat{ContactShape::Kind::flat, kWidth, 0, 0.02};
  const double k = 1e9, limit = kFck * 0.02;
  CrushingState st;
  EXPECT_DOUBLE_EQ(crushing_force(flat, 0.0005, k, kFck, st), 0.5e6);
  EXPECT_EQ(st.permanent, 0.0);
  EXPECT_DOUBLE_EQ(crushing_force(flat, 0.01, k, kFck, st), limit);
  EXPECT_NEAR(st.permanent, 0.01 - limit / k, 1e-15);
  EXPECT_GT(st.dissipated, 0.0);
  EXPECT_NEAR(crushing_force(flat, st.permanent + 0.0002, k, kFck, st), 0.2e6, 1e-6);
}


// A quasi-static push on a DCP segment: the anchorage's stiffness up to its
// strength, then yielding, softening to the residual, unloading elastically.
TEST(Anchorage, QuasiStaticPushGivesTheStiffnessAndYieldsAtTheStrength) {
  const AnchorageLaw law{23.2e6, 0, 259e3, 50e3, 0.020};
  AnchorageState st;
  EXPECT_DOUBLE_EQ(anchorage_force(law, 0.005, 0, st), 23.2e6 * 0.005);
  EXPECT_FALSE(st.yielded());
  double peak = 0, at_peak = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double u = 0.060 * i / 1000;
    const double f = anchorage_force(law, u, 0, st);
    if (f > peak) peak = f, at_peak = u;
  }
  std::printf("[ measured ] anchorage: peak %.1f kN at %.2f mm, then %.1f kN at 60 mm\n", peak / 1e3, at_peak * 1e3,
              anchorage_force(law, 0.060, 0, st) / 1e3);
  EXPECT_NEAR(peak, law.strength, 0.01 * law.strength);
  EXPECT_NEAR(at_peak, law.strength / law.stiffness, 1e-4);
  EXPECT_TRUE(st.yielded());
  EXPECT_NEAR(anchorage_force(law, 0.060, 0, st), law.residual, 1.0);  // softened to the residual
  const double plastic = st.plastic;
  EXPECT_GT(plastic, 0.040);
  // Unloading is elastic from the permanent set; pulled back it yields
  // at the residual capacity the other way.
  EXPECT_NEAR(anchorage_force(law, plastic + 0.001, 0, st), law.stiffness * 0.001, 1.0);
  EXPECT_NEAR(anchorage_force(law, plastic - 0.010, 0, st), -law.residual, 1.0);
}

TEST(Anchorage, DampingAddsToTheSpring) {
  const AnchorageLaw law{23.2e6, 26e3, 259e3, 50e3, 0.020};
  AnchorageState st;
  EXPECT_DOUBLE_EQ(anchorage_force(law, 0.001, 0.5, st), 23.2e6 * 0.001 + 26e3 * 0.5);
}

TEST(Crushing, DampingRatioGivesTheRestitution) {
  // A mass meeting a linear spring-damper at 1 m/s, damped by the ratio
  // for e = 0.8, leaves it (spring back at its free length) at 0.8 m/s.
  // Small steps: this checks the formula, not the world's integration.
  const double m = 1000, k = 1e8, zeta = damping_ratio(0.8);
  EXPECT_NEAR(zeta, 0.0709, 1e-4);
  const double c = 2 * zeta * std::sqrt(k * m), h = 1e-7;
  double x = 0, v = -1;  // x < 0: in contact
  do {
    v += -(k * x + c * v) / m * h;
    x += v * h;
  } while (x < 0);
  EXPECT_NEAR(v, 0.8, 2e-3);
  EXPECT_DOUBLE_EQ(damping_ratio(1.0), 0.0);
}


// Steps a part of mass m through one impact with resolve_normal, as the
// world does (each step's end state starts the next), from a 1 mm gap at
// speed v. Returns the total impulse; `rebound` gets the leaving rate.
double impact_by_steps(const ContactShape& shape, double m, double v, double k, double c, double pressure, double dt,
                       CrushingState& st, double* rebound, double* peak) {
  double depth = -0.001, rate = v, impulse = 0;
  *peak = 0;
  for (int i = 0; i < 100000 && !(rate < 0 && depth < st.permanent - 0.001); ++i) {
    const NormalStep r = resolve_normal(shape, {depth, rate, 1 / m, 0}, k, c, pressure, dt, st);
    depth = r.depth, rate = r.rate, impulse += r.impulse;
    *peak = std::max(*peak, r.peak_force);
  }
  *rebound = -rate;
  return impulse;
}

TEST(Crushing, AResolvedElasticImpactDoesNotDependOnTheStep) {
  // A 1000 kg part's flat face (0.5 m square) onto a concrete face at
  // 3 m/s: the contact (k ~ 1e10 N/m) rings for under a millisecond,
  // shorter than the steps below, and its peak (v sqrt(k m), some 9 MN)
  // stays under f_ck times the overlap (12.5 MN): elastic. The impulse and the rebound are those of the law stepped at
  // 1 us (the reference; its rebound is e v less the contact's end once
  // the damper would pull, within 2 %), at every step.
  const double m = 1000, v = 3, e = 0.8;
  const ContactShape flat{ContactShape::Kind::flat, 0.5, 0, 0.25};
  const double k = elastic_stiffness(concrete_steel_modulus(), flat.width);
  ASSERT_GT(std::sqrt(k / m) * 0.125e-3, 0.3);  // unresolved by even the finest step
  const double c = 2 * damping_ratio(e) * std::sqrt(k * m);
  CrushingState fine;
  double ref_rebound = 0, ref_peak = 0;
  const double ref_impulse = impact_by_steps(flat, m, v, k, c, 50e6, 1e-6, fine, &ref_rebound, &ref_peak);
  EXPECT_NEAR(ref_rebound, e * v, 0.02 * e * v);
  EXPECT_NEAR(ref_impulse, m * (v + ref_rebound), 1e-6 * ref_impulse);
  for (const double dt : {2e-3, 0.5e-3, 0.25e-3, 0.125e-3}) {
    CrushingState st;
    double rebound = 0, peak = 0;
    const double impulse = impact_by_steps(flat, m, v, k, c, 50e6, dt, st, &rebound, &peak);
    EXPECT_NEAR(impulse, ref_impulse, 0.005 * ref_impulse) << "dt " << dt;
    EXPECT_NEAR(rebound, ref_rebound, 0.005 * ref_rebound) << "dt " << dt;
    EXPECT_NEAR(peak, ref_peak, 0.01 * ref_peak) << "dt " << dt;
    EXPECT_DOUBLE_EQ(st.permanent, 0.0);  // below the limit, a flat face does not crush
  }
}

TEST(Crushing, AResolvedCrushingImpactSpendsItsEnergyInTheDent) {
  // A wheel's rim (1000 kg at 1.8 m/s: a fall of 165 mm) onto a sleeper's
  // arris. The force follows the limit F = C sqrt(d), C = f_ck 2 b sqrt(2 R),
  // so the deepest indentation (the dent plus the elastic F/k) follows from
  // the energy, (2/3) C d^(3/2) = m v^2 / 2; the rebound gives back only the
  // elastic energy; both are the same at every step.
  const double m = 1000, v = 1.8, energy = 0.5 * m * v * v;
  const ContactShape rim{ContactShape::Kind::curved_face, kWidth, kRadius};
  const double k = elastic_stiffness(concrete_steel_modulus(), kWidth);
  const double c = 2 * damping_ratio(0.8) * std::sqrt(k * m);
  const double coefficient = kFck * 2 * kWidth * std::sqrt(2 * kRadius);
  const double deepest = std::pow(1.5 * energy / coefficient, 2.0 / 3.0);
  for (const double dt : {1e-3, 0.5e-3, 0.25e-3, 0.125e-3}) {
    CrushingState st;
    double rebound = 0, peak = 0;
    impact_by_steps(rim, m, v, k, c, kFck, dt, st, &rebound, &peak);
    EXPECT_NEAR(st.permanent + peak / k, deepest, 0.01 * deepest) << "dt " << dt;
    EXPECT_LE(peak, kFck * contact_area(rim, st.permanent + peak / k) * (1 + 1e-9)) << "dt " << dt;
    EXPECT_GT(st.dissipated, 0.9 * energy) << "dt " << dt;
    EXPECT_LT(0.5 * m * rebound * rebound, 0.5 * peak * peak / k) << "dt " << dt;  // no more than the elastic energy
  }
}

TEST(Crushing, AResolvedRestingContactCarriesTheLoad) {
  // A part resting on a face under gravity: the step's impulse is its
  // weight times dt, and it stays where it is.
  const double m = 1000, g = 9.81;
  const ContactShape flat{ContactShape::Kind::flat, 0.5, 0, 0.25};
  const double k = elastic_stiffness(concrete_steel_modulus(), flat.width);
  const double c = 2 * damping_ratio(0.8) * std::sqrt(k * m);
  CrushingState st;
  const double dt = 0.5e-3, rest = m * g / k;
  const NormalStep r = resolve_normal(flat, {rest, 0, 1 / m, g}, k, c, 50e6, dt, st);
  EXPECT_NEAR(r.impulse, m * g * dt, 1e-9 * m * g * dt);
  EXPECT_NEAR(r.depth, rest, 1e-9 * rest);
  EXPECT_NEAR(r.rate, 0, 1e-9);
  EXPECT_NEAR(r.elastic, rest, 1e-9 * rest);
}

}  // namespace
// A flat steel face striking a concrete face hard (a derailed wheelset's
// side face thrown against a wall at 38 m/s, as at 300 km/h): the force
// stays at the strength over the overlap, the strike's energy goes into
// the dent, and almost none comes back.
TEST(Crushing, AHardFlatStrikeCrushesOverTheOverlap) {
  const double m = 350, v = 38, area = 0.05;
  const ContactShape flat{ContactShape::Kind::flat, 0.67, 0, area};
  const double k = elastic_stiffness(concrete_steel_modulus(), flat.width);
  const double c = 2 * damping_ratio(0.8) * std::sqrt(k * m);
  const double pressure = 3 * kFck;  // confined under a face
  CrushingState st;
  double rebound = 0, peak = 0;
  impact_by_steps(flat, m, v, k, c, pressure, 0.5e-3, st, &rebound, &peak);
  EXPECT_LE(peak, pressure * area * (1 + 1e-9));
  EXPECT_NEAR(st.permanent, 0.5 * m * v * v / (pressure * area), 0.02 * st.permanent);
  EXPECT_LT(0.5 * m * rebound * rebound, 0.01 * 0.5 * m * v * v);
}

}  // namespace derail::impact
