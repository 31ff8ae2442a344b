// Segmented box beams with per-segment twist, pretwist and sweep ([[mesh.segment]] twist_deg, pretwist_deg,
// sweep_deg; meshing/box_segment_frames.cpp):
// - node positions and material axes against the rotation formulas, applied independently (tip inward: each
//   segment and everything outboard turned about the vertical through its inboard end);
// - a cantilever pretwisted by a constant angle (EI_flap != EI_lag) under a vertical tip load: coupled flap
//   and lag deflections of the rotated principal-axis Timoshenko beam;
// - a linearly twisted beam: MacNeal and Harder (1985) with the twist split over two segments, and a beam
//   with a kinked twist distribution against the numerically integrated twisted Timoshenko beam;
// - a swept (kinked) cantilever against Castigliano's theorem: a vertical tip load (bending and torsion of the
//   inboard leg) and a load along the span (the sweep turns it into in-plane bending);
// - the seed-000 two-path example's blade geometry (Table 1) and bad input (exit 2 naming the key).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "rotor3d/io/case_file.hpp"
#include "rotor3d/io/model.hpp"
#include "rotor3d/solver/blade_airloads.hpp"
#include "support.hpp"

using namespace rotor3d;
using namespace rotor3d::testing;

namespace {
constexpr double kDeg = M_PI / 180.0;

BoxSegment segment(double length, double chord, double thickness, int elements, double twist = 0.0,
                   double pretwist = 0.0, double sweep = 0.0) {
    BoxSegment g;
    g.length = length;
    g.chord = chord;
    g.thickness = thickness;
    g.elements = elements;
    g.twist_deg = twist;
    g.pretwist_deg = pretwist;
    g.sweep_deg = sweep;
    return g;
}

BoxMeshSpec segmented(std::vector<BoxSegment> segments, int ny, int nz) {
    BoxMeshSpec spec;
    spec.origin = Eigen::Vector3d(0.0, 0.0, 0.0);
    spec.elements = {1, ny, nz};
    spec.segments = std::move(segments);
    return spec;
}

// Turns p about the vertical axis through (x0, 0, 0) by psi (rad): + moves +X toward +Y.
Eigen::Vector3d aboutVertical(const Eigen::Vector3d& p, double x0, double psi) {
    const double dx = p.x() - x0, c = std::cos(psi), s = std::sin(psi);
    return {x0 + c * dx - s * p.y(), s * dx + c * p.y(), p.z()};
}
}  // namespace

TEST(BoxTwistSweep, NodePositionsFollowTheRotationFormulas) {
    const std::vector<BoxSegment> segs = {segment(0.2, 0.04, 0.010, 2, 10.0, 5.0), segment(0.1, 0.03, 0.010, 1, 0.0, 20.0, -10.0),
                                          segment(0.3, 0.02, 0.008, 3, -30.0, 0.0, 15.0)};
    const int ny = 2, nz = 1;
    const Mesh mesh = makeBoxMesh(segmented(segs, ny, nz));
    const int py = 2 * ny + 1, pz = 2 * nz + 1;
    // Straight reference: stations along X, their segment, section size (interface = mean), angle (deg).
    struct St {
        double x, chord, thickness, theta;
        int first_of = -1;  // the interface (or root) station where segment `first_of` starts
    };
    std::vector<St> st;
    double x0 = 0.0, base = 0.0;
    for (std::size_t s = 0; s < segs.size(); ++s) {
        const BoxSegment& g = segs[s];
        if (s == 0) st.push_back({0.0, g.chord, g.thickness, g.pretwist_deg, 0});
        else {
            St& f = st.back();  // interface: mean section, half the pretwist step
            f.chord = 0.5 * (f.chord + g.chord);
            f.thickness = 0.5 * (f.thickness + g.thickness);
            f.theta = base + 0.5 * g.pretwist_deg;
            f.first_of = static_cast<int>(s);
        }
        for (int i = 1; i <= 2 * g.elements; ++i)
            st.push_back({x0 + g.length * i / (2.0 * g.elements), g.chord, g.thickness,
                          base + g.pretwist_deg + g.twist_deg * i / (2.0 * g.elements)});
        x0 += g.length;
        base += g.pretwist_deg + g.twist_deg;
    }
    const int px = static_cast<int>(st.size());
    ASSERT_EQ(mesh.nodeCount(), static_cast<std::size_t>(px * py * pz));
    std::vector<Eigen::Vector3d> expected(mesh.nodeCount());
    auto id = [&](int i, int j, int k) { return (k * py + j) * px + i; };
    for (int k = 0; k < pz; ++k)
        for (int j = 0; j < py; ++j)
            for (int i = 0; i < px; ++i) {
                const double y = (double(j) / (py - 1) - 0.5) * st[i].chord, z = (double(k) / (pz - 1) - 0.5) * st[i].thickness;
                const double a = st[i].theta * kDeg;
                expected[id(i, j, k)] = {st[i].x, std::cos(a) * y - std::sin(a) * z, std::sin(a) * y + std::cos(a) * z};
            }
    // Sweep, tip inward: segment s and everything outboard about the vertical through its inboard end; the
    // mid station of the element inboard of a kink takes half the displacement of the interface nodes.
    for (int s = static_cast<int>(segs.size()) - 1; s >= 0; --s) {
        const double psi = segs[s].sweep_deg * kDeg;
        if (psi == 0.0) continue;
        int first = 0;
        while (st[first].first_of != s) ++first;
        const double xs = st[first].x;
        for (int k = 0; k < pz; ++k)
            for (int j = 0; j < py; ++j) {
                if (first > 0) {
                    const Eigen::Vector3d& p = expected[id(first, j, k)];
                    expected[id(first - 1, j, k)] += 0.5 * (aboutVertical(p, xs, psi) - p);
                }
                for (int i = first; i < px; ++i) expected[id(i, j, k)] = aboutVertical(expected[id(i, j, k)], xs, psi);
            }
    }
    double worst = 0.0;
    for (std::size_t n = 0; n < mesh.nodeCount(); ++n) {
        worst = std::max(worst, (mesh.nodes[n] - expected[n]).norm());
    }
    std::printf("segmented box, 3 segments with twist, pretwist, sweep: worst node distance %.2e m\n", worst);
    EXPECT_LT(worst, 1e-15 * 0.6 * 100);  // round-off of a 0.6 m beam
    // Material axes: axis1 along the swept pitch axis, axis2 along the section's chord at the element centre.
    ASSERT_EQ(mesh.elementCount(), 6u * ny * nz);
    const double psi_of_element[6] = {0, 0, -10, 5, 5, 5};  // cumulative sweep per element (segments 2, 1, 3 elements)
    for (int e = 0; e < 6; ++e) {
        const double psi = psi_of_element[e] * kDeg, theta = st[2 * e + 1].theta * kDeg;
        const Eigen::Vector3d a1(std::cos(psi), std::sin(psi), 0.0);
        const Eigen::Vector3d a2(-std::sin(psi) * std::cos(theta), std::cos(psi) * std::cos(theta), std::sin(theta));
        EXPECT_LT((mesh.element_axis1[e] - a1).norm(), 1e-14) << e;
        EXPECT_LT((mesh.element_axis2[e] - a2).norm(), 1e-14) << e;
    }
    // Station planes recorded for the airloads and mode labels (swept: not X = const).
    ASSERT_EQ(mesh.node_station.size(), mesh.nodeCount());
    EXPECT_EQ(mesh.node_station[id(7, 3, 2)], 7);
    // Positive sweep moves the tip forward (+Y, toward the leading edge): -10 + 15 = +5 deg at the tip.
    EXPECT_GT(expected[id(px - 1, 2, 1)].y(), 0.0);
    EXPECT_TRUE(makeBoxMesh(segmented({segment(0.2, 0.04, 0.01, 2, 10.0)}, 2, 1)).node_station.empty());  // unswept
    const QualityReport q = meshQuality(mesh);
    EXPECT_TRUE(q.inverted_elements.empty());
}

TEST(BoxTwistSweep, PretwistedCantileverBendsAboutItsRotatedPrincipalAxes) {
    // L = 1 m, chord b = 0.05, thickness h = 0.02 (EI_lag / EI_flap = 6.25), turned 30 deg nose up over its
    // whole length (pretwist_deg of the only segment: the root face too), nu = 0; vertical tip load P.
    // Principal-axis Timoshenko beam: normal n = (0, -sin a, cos a), chord t = (0, cos a, sin a);
    // delta_n = P cos a (L^3 / 3 E I_flap + L / k G A), delta_t = P sin a (L^3 / 3 E I_lag + L / k G A), k = 5/6.
    const double L = 1.0, b = 0.05, h = 0.02, E = 70e9, a = 30.0 * kDeg, P = 10.0;
    const double G = E / 2.0, A = b * h, If = b * h * h * h / 12.0, Il = h * b * b * b / 12.0, k = 5.0 / 6.0;
    const double dn = P * std::cos(a) * (L * L * L / (3 * E * If) + L / (k * G * A));
    const double dt = P * std::sin(a) * (L * L * L / (3 * E * Il) + L / (k * G * A));
    const double uy = -dn * std::sin(a) + dt * std::cos(a), uz = dn * std::cos(a) + dt * std::sin(a);
    Cantilever c(segmented({segment(L, b, h, 20, 0.0, 30.0)}, 2, 2), isotropic(E, 0.0), 1.0);
    const StaticResult r = c.tipLoad({0.0, 0.0, P}, false);
    ASSERT_TRUE(r.converged);
    const Eigen::Vector3d tip = c.meanTip(r.displacement);
    std::printf("pretwisted 30 deg cantilever: uy %.6e (closed form %.6e, %+.3f %%), uz %.6e (%.6e, %+.3f %%)\n", tip.y(), uy,
                100 * (tip.y() / uy - 1), tip.z(), uz, 100 * (tip.z() / uz - 1));
    // L/h = 50 and 20 (chord): the solid's end effects are O(h/L)^2, under 0.3 % (test_cantilever thin elements).
    // The lag coupling uy (zero without the pretwist) is -0.47 uz here: a wrong angle or sense fails it.
    EXPECT_NEAR(tip.z() / uz, 1.0, 0.005);
    EXPECT_NEAR(tip.y() / uy, 1.0, 0.005);
    EXPECT_LT(uy, 0.0);  // nose up: the stiff chord leans toward +Z, a vertical load pushes the tip back (-Y)
}

TEST(BoxTwistSweep, LinearTwistOverTwoSegmentsIsMacNealHarder) {
    // MacNeal and Harder (1985) twisted beam (tests/test_twisted_beam.cpp): 90 deg over L = 12 as two segments
    // of 45 deg: the same nodes as the single box's twist_deg, reference 5.424e-3 (in-plane), 1.754e-3.
    BoxMeshSpec spec = segmented({segment(6.0, 1.1, 0.32, 12, 45.0), segment(6.0, 1.1, 0.32, 12, 45.0)}, 2, 1);
    Cantilever c(spec, isotropic(29e6, 0.22), 1.0);
    BoxMeshSpec single = box(12.0, 1.1, 0.32, {24, 2, 1});
    single.twist_deg = 90.0;
    single.origin = Eigen::Vector3d(0.0, -0.55, -0.16);
    const Mesh reference = makeBoxMesh(single);
    ASSERT_EQ(reference.nodeCount(), c.mesh.nodeCount());
    double worst = 0.0;
    for (std::size_t n = 0; n < reference.nodeCount(); ++n) worst = std::max(worst, (reference.nodes[n] - c.mesh.nodes[n]).norm());
    EXPECT_LT(worst, 1e-13);
    const double w_in = c.meanTip(c.tipLoad({0, 0, 1.0}, false).displacement).z();
    const double w_out = c.meanTip(c.tipLoad({0, 1.0, 0}, false).displacement).y();
    std::printf("MacNeal-Harder as 2 segments: in-plane %.5e (ref 5.424e-3), out-of-plane %.5e (ref 1.754e-3)\n", w_in, w_out);
    EXPECT_NEAR(w_in / 5.424e-3, 1.0, 0.01);  // beam-theory references, good solid elements 0.99-1.00
    EXPECT_NEAR(w_out / 1.754e-3, 1.0, 0.01);
}

TEST(BoxTwistSweep, KinkedTwistAgainstTheIntegratedTwistedBeam) {
    // L = 1 m in two segments: +40 deg over the first 0.5 m, then a 10 deg pretwist step and -30 deg over the
    // second; b = 0.05, h = 0.02, nu = 0. Tip force F (Y and Z). Twisted Timoshenko beam with the principal axes
    // following theta(x): u_tip = int_0^L (L - x)^2 S(x) dx F + L F / (k G A), S = t t^T / E I_lag + n n^T / E I_flap,
    // integrated by Simpson's rule (4000 intervals); theta(x) as the mesh's: the step spread over the two half
    // elements at the interface (half at the interface station), linear between those stations.
    const double L = 1.0, b = 0.05, h = 0.02, E = 70e9, G = E / 2.0, k = 5.0 / 6.0;
    const double A = b * h, If = b * h * h * h / 12.0, Il = h * b * b * b / 12.0;
    const int n_el = 10;  // per segment
    const double half = 0.5 * L / (2 * n_el);
    auto theta = [&](double x) {  // deg
        if (x <= 0.5 - half) return 40.0 * x / 0.5;
        if (x >= 0.5 + half) return 50.0 - 30.0 * (x - 0.5) / 0.5;
        const double lo = 40.0 * (0.5 - half) / 0.5, mid = 45.0, hi = 50.0 - 30.0 * half / 0.5;
        return x < 0.5 ? lo + (mid - lo) * (x - (0.5 - half)) / half : mid + (hi - mid) * (x - 0.5) / half;
    };
    Eigen::Matrix2d compliance = Eigen::Matrix2d::Zero();  // (y, z) tip displacement per (Fy, Fz)
    const int m = 4000;
    for (int i = 0; i <= m; ++i) {
        const double x = L * i / m, a = theta(x) * kDeg, w = (i == 0 || i == m) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        const Eigen::Vector2d t(std::cos(a), std::sin(a)), nrm(-std::sin(a), std::cos(a));
        compliance += w * (L - x) * (L - x) * (t * t.transpose() / (E * Il) + nrm * nrm.transpose() / (E * If)) * (L / m / 3.0);
    }
    compliance += Eigen::Matrix2d::Identity() * L / (k * G * A);
    Cantilever c(segmented({segment(0.5, b, h, n_el, 40.0), segment(0.5, b, h, n_el, -30.0, 10.0)}, 2, 2), isotropic(E, 0.0), 1.0);
    for (int dir = 0; dir < 2; ++dir) {
        const Eigen::Vector3d F = dir == 0 ? Eigen::Vector3d(0, 10.0, 0) : Eigen::Vector3d(0, 0, 10.0);
        const Eigen::Vector3d tip = c.meanTip(c.tipLoad(F, false).displacement);
        const Eigen::Vector2d ref = compliance * F.tail<2>();
        std::printf("kinked twist, F along %c: tip (y, z) = (%.6e, %.6e), integrated beam (%.6e, %.6e)\n", dir ? 'Z' : 'Y',
                    tip.y(), tip.z(), ref.x(), ref.y());
        // The beam integral neglects the trapeze and warping terms of a twisted beam (O((theta' b)^2) ~ 5e-3
        // here: theta' = 1.4 rad/m, b = 0.05) and the solid's O(h/L)^2 end effects: 0.5 % of the deflection.
        EXPECT_NEAR((tip.tail<2>() - ref).norm() / ref.norm(), 0.0, 0.005);
    }
}

TEST(BoxTwistSweep, SweptCantileverAgainstCastigliano) {
    // Two legs of a = b = 0.5 m, square section s = 0.02 m, the outboard leg swept forward by psi = 20 deg;
    // vertical tip load P. Castigliano: the inboard leg bends under P (a + b cos psi - x) and twists under
    // P b sin psi; the outboard leg bends under P (b - s):
    //   w = P [((a + b cos psi)^3 - (b cos psi)^3) / 3 EI + b^3 / 3 EI + (b sin psi)^2 a / GJ + (a + b) / k G A],
    // J = 0.1406 s^4 (Saint-Venant square, Timoshenko and Goodier), k = 5/6.
    const double a = 0.5, bb = 0.5, s = 0.02, E = 70e9, nu = 0.3, G = E / (2 * (1 + nu)), P = 10.0, psi = 20.0 * kDeg;
    const double I = std::pow(s, 4) / 12.0, J = 0.140577 * std::pow(s, 4), A = s * s, k = 5.0 / 6.0;
    const double bend = (std::pow(a + bb * std::cos(psi), 3) - std::pow(bb * std::cos(psi), 3)) / (3 * E * I) + std::pow(bb, 3) / (3 * E * I);
    const double torsion = std::pow(bb * std::sin(psi), 2) * a / (G * J), shear = (a + bb) / (k * G * A);
    const double w = P * (bend + torsion + shear);
    Cantilever c(segmented({segment(a, s, s, 20), segment(bb, s, s, 20, 0.0, 0.0, 20.0)}, 2, 2), isotropic(E, nu), 1.0);
    const StaticResult r = c.tipLoad({0.0, 0.0, P}, false);
    ASSERT_TRUE(r.converged);
    const double tip = c.meanTip(r.displacement).z();
    std::printf("swept 20 deg cantilever: tip w %.6e, Castigliano %.6e (%+.3f %%; torsion share %.1f %%, unswept %.6e)\n", tip, w,
                100 * (tip / w - 1), 100 * torsion / (bend + torsion + shear), P * (std::pow(a + bb, 3) / (3 * E * I) + shear));
    // Solid vs beam: the clamp's restrained warping stiffens the inboard leg's torsion (test_bearingless_root: +0.9 % on
    // a 16x2x2 flexbeam) and the kink's local flexibility is O(s / a): within 1 % of the deflection. The vertical
    // deflection hardly depends on the sweep (shorter bending arm, added torsion: +0.11 % from 0 to 20 deg), so the
    // load along the span below is the sweep's sharp check.
    EXPECT_NEAR(tip / w, 1.0, 0.01);
    // Tip load P along X (as a centrifugal pull): the inboard leg bends in-plane under the constant moment
    // P b sin psi, the outboard leg under P (b - s) sin psi (Castigliano, with axial and shear terms):
    //   u = P [(b sin psi)^2 a / EI + sin^2 psi b^3 / 3 EI + (a + cos^2 psi b) / EA + sin^2 psi b / k G A],
    //   v = -P sin psi [b (c a - a^2 / 2) / EI + cos psi b^3 / 3 EI - cos psi b / EA + cos psi b / k G A], c = a + b cos psi.
    // Unswept, u would be the axial P (a + b) / EA only: 600 times smaller.
    const double c_arm = a + bb * std::cos(psi), sn = std::sin(psi), cs = std::cos(psi), EI = E * I, EA = E * A;
    const double u = P * (std::pow(bb * sn, 2) * a / EI + sn * sn * std::pow(bb, 3) / (3 * EI) + (a + cs * cs * bb) / EA + sn * sn * bb / (k * G * A));
    const double v = -P * sn * (bb * (c_arm * a - a * a / 2) / EI + cs * std::pow(bb, 3) / (3 * EI) - cs * bb / EA + cs * bb / (k * G * A));
    const StaticResult pull = c.tipLoad({P, 0.0, 0.0}, false);
    ASSERT_TRUE(pull.converged);
    const Eigen::Vector3d t = c.meanTip(pull.displacement);
    std::printf("swept 20 deg cantilever, tip load along X: u %.6e (Castigliano %.6e, %+.3f %%), v %.6e (%.6e, %+.3f %%)\n", t.x(), u,
                100 * (t.x() / u - 1), t.y(), v, 100 * (t.y() / v - 1));
    // In-plane bending of the square legs (as the vertical case) plus the kink: 1 %.
    EXPECT_NEAR(t.x() / u, 1.0, 0.01);
    EXPECT_NEAR(t.y() / v, 1.0, 0.01);
}

TEST(BoxTwistSweep, AirloadStationsOfASweptTwistedBladeTakeTheMeshPitch) {
    // Hub radius 0.1 m, R = 1 m: 0.2 m straight, then 0.7 m with a 14 deg pretwist step, -8 deg linear twist and
    // 2 deg sweep back (the seed-000 junction). Hover at zero inflow: the air at every station comes along -Y
    // (in the station plane), so each station's angle of attack is its chord line's pitch. The airloads must
    // find all 33 node planes (15 nodes each) of the swept mesh and read the pitch from them (not from
    // [aero] twist_deg). The chord is taken from the plane's Y-Z extent: atan(tan theta / cos psi) instead of
    // theta, 1.5e-4 rad at 14 deg and 2 deg of sweep: 0.01 deg.
    BoxMeshSpec spec = segmented({segment(0.2, 0.1, 0.012, 4), segment(0.7, 0.1, 0.012, 12, -8.0, 14.0, -2.0)}, 2, 1);
    spec.origin = Eigen::Vector3d(0.1, 0.0, 0.0);
    Mesh mesh = makeBoxMesh(spec);
    RotatingFrame frame;
    frame.omega = 80.0;
    frame.axis = Eigen::Vector3d::UnitZ();
    frame.point = Eigen::Vector3d::Zero();
    FlightCondition flight;
    flight.omega = frame.omega;
    flight.radius = 1.0;
    auto thin = [](double, double alpha, double) { return aero::SectionCoefficientValues{2.0 * M_PI * alpha, 0.01, 0.0}; };
    const BladeAirloads airloads(mesh, frame, flight, thin, 0.0);
    ASSERT_EQ(airloads.stationCount(), 33u);
    for (std::size_t k = 0; k < 33; ++k) EXPECT_EQ(airloads.stationNodes(k).size(), 15u) << k;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3 * mesh.nodeCount());
    Eigen::VectorXd force = Eigen::VectorXd::Zero(3 * mesh.nodeCount());  // nodalForces adds to it
    std::vector<StationLoad> loads;
    airloads.nodalForces(0.0, zero, zero, InducedInflow{}, force, &loads);
    ASSERT_EQ(loads.size(), 33u);
    double worst = 0.0;
    for (std::size_t k = 0; k < 33; ++k) {
        // Mesh pitch: 0 inboard (stations 0-7, the wedge mid station 7 too), 7 deg at the interface (8), then
        // 14 - 8 (i - 8) / 24 deg.
        const double theta = k < 8 ? 0.0 : (k == 8 ? 7.0 : 14.0 - 8.0 * (k - 8) / 24.0);
        worst = std::max(worst, std::abs(loads[k].alpha / kDeg - theta));
        EXPECT_NEAR(airloads.stationPitch(k) / kDeg, theta, 0.01) << k;  // what the twist-mismatch warning reads
    }
    std::printf("swept, twisted blade: 33 stations, worst |alpha - mesh pitch| = %.2e deg\n", worst);
    EXPECT_LT(worst, 0.01);
    // Without the recorded node planes the stations of the swept part fall apart (planes of constant X).
    mesh.node_station.clear();
    const BladeAirloads by_x(mesh, frame, flight, thin, 0.0);
    EXPECT_LT(by_x.stationCount(), 33u);
}

TEST(BoxTwistSweep, TwoPathExampleCarriesTable1Geometry) {
    // bearingless_two_path.toml: 14 deg pretwist over the clevis plus the -8 deg linear twist from the junction to
    // the tip (6 deg at the tip), and everything from the junction outboard swept back 2 deg.
    const CaseFile cf = readCaseFile(std::string(ROTOR3D_SOURCE_DIR) + "/examples/bearingless_itr/bearingless_two_path.toml");
    const Model model = buildModel(cf);
    const Mesh& mesh = model.mesh;
    const auto& segs = cf.mesh.box.segments;
    double junction = 0.0, outboard = 0.0;
    for (std::size_t s = 0; s < segs.size(); ++s) (segs[s].hasTube() ? junction : outboard) += segs[s].length;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int n : mesh.tip_nodes) centroid += mesh.nodes[n];
    centroid /= mesh.tip_nodes.size();
    std::printf("two-path example tip: centroid (%.6f, %.6f, %.6f) m\n", centroid.x(), centroid.y(), centroid.z());
    const double sweep = -2.0 * kDeg;
    EXPECT_NEAR(centroid.x(), junction + outboard * std::cos(sweep), 1e-12);
    EXPECT_NEAR(centroid.y(), outboard * std::sin(sweep), 1e-12);
    EXPECT_NEAR(centroid.z(), 0.0, 1e-12);
    // The last element's material axis 2 (the chord): R_z(psi) R_x(theta) y at its centre, half an element inboard
    // of the tip (6 deg), where the linear twist is 8 deg x (half an element / junction-to-tip) higher.
    const Eigen::Vector3d axis2 = mesh.element_axis2.back();
    EXPECT_NEAR(std::asin(axis2.z()) / kDeg, 6.0 + 8.0 * 0.5 * (segs.back().length / segs.back().elements) / outboard, 1e-4);  // the file's 6 digits
    EXPECT_NEAR(std::atan2(-axis2.x(), axis2.y()) / kDeg, -2.0, 1e-9);
}

TEST(BoxTwistSweep, BadGeometryKeysAreInputErrors) {
    const std::string path = std::string(ROTOR3D_SOURCE_DIR) + "/examples/bearingless_itr/bearingless_two_path.toml";
    std::stringstream buffer;
    buffer << std::ifstream(path).rdbuf();
    const std::string text = buffer.str();
    const auto dir = std::filesystem::temp_directory_path() / "rotor3d_box_twist_sweep";
    std::filesystem::create_directories(dir);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"sweep_deg = -2", "sweep_deg = -45"}, {"sweep_deg = -2", "sweep_deg = \"back\""},
        {"twist_deg = -2.46154", "twist_deg = 400"}, {"twist_deg = -2.46154", "pretwist_deg = 120"}};
    for (std::size_t i = 0; i < cases.size(); ++i) {
        std::string edited = text;
        const auto at = edited.find(cases[i].first);
        ASSERT_NE(at, std::string::npos) << cases[i].first;
        edited.replace(at, cases[i].first.size(), cases[i].second);
        const auto file = dir / ("bad" + std::to_string(i) + ".toml"), err = dir / ("bad" + std::to_string(i) + ".err");
        std::ofstream(file) << edited;
        const std::string cmd = std::string(ROTOR3D_BINARY) + " check " + file.string() + " --quiet --out " + (dir / "out").string() + " 2> " + err.string();
        const int status = std::system(cmd.c_str());
        std::stringstream message;
        message << std::ifstream(err).rdbuf();
        const std::string key = cases[i].second.substr(0, cases[i].second.find(' '));
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << cases[i].second << ": " << message.str();
        EXPECT_NE(message.str().find(key), std::string::npos) << message.str();
        EXPECT_NE(message.str().find("mesh.segment"), std::string::npos) << message.str();
    }
}

TEST(BoxTwistSweep, TwistedPlanformOnAnUntwistedMeshWarns) {
    // The airloads fly the mesh's pitch; [aero] twist_deg feeds only the rigid-blade estimates. A box blade without
    // segment twist under a -8 deg planform must say so (stderr, also with --quiet); with the mesh twisted to the
    // same pitch it must not. One revolution at 30 deg steps of the near-rigid hover blade (about 1 s).
    const std::string base = std::string(ROTOR3D_SOURCE_DIR) + "/tests/verification/data/hover_stiff_blade.toml";
    std::stringstream buffer;
    buffer << std::ifstream(base).rdbuf();
    std::string text = buffer.str();
    auto replace = [&](std::string& t, const std::string& from, const std::string& to) {
        const auto at = t.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        t.replace(at, from.size(), to);
    };
    replace(text, "twist_deg = [0.0, 0.0]", "twist_deg = [6.0, -2.0]");  // -8 deg from 0.1 R to the tip, 0 at 0.75 R
    replace(text, "revolutions = 3", "revolutions = 1\nazimuth_step_deg = 30.0");
    std::string twisted = text;
    replace(twisted, "size = [0.9, 0.08, 0.008]\norigin = [0.1, -0.04, -0.004]\nelements = [12, 1, 1]\nmaterial = \"stiff\"",
            "elements = [1, 1, 1]\norigin = [0.1, -0.04, -0.004]\n[[mesh.segment]]\nlength = 0.9\nsize = [0.08, 0.008]\n"
            "elements = 12\nmaterial = \"stiff\"\npretwist_deg = 6.0\ntwist_deg = -8.0");
    const auto dir = std::filesystem::temp_directory_path() / "rotor3d_twist_warning";
    std::filesystem::create_directories(dir);
    auto stderrOf = [&](const std::string& name, const std::string& content) {
        const auto file = dir / (name + ".toml"), err = dir / (name + ".err");
        std::ofstream(file) << content;
        const std::string cmd = "OMP_WAIT_POLICY=passive " + std::string(ROTOR3D_BINARY) + " transient " + file.string() +
                                " --quiet --threads 1 --out " + (dir / name).string() + " 2> " + err.string();
        EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0) << cmd;
        std::stringstream e;
        e << std::ifstream(err).rdbuf();
        return e.str();
    };
    const std::string untwisted_err = stderrOf("untwisted", text);
    std::printf("untwisted mesh: %s", untwisted_err.c_str());
    EXPECT_NE(untwisted_err.find("warning"), std::string::npos);
    EXPECT_NE(untwisted_err.find("twist_deg"), std::string::npos);
    EXPECT_NE(untwisted_err.find("mesh 0.00 deg"), std::string::npos);  // names the mesh's pitch at the worst station
    const std::string twisted_err = stderrOf("twisted", twisted);
    EXPECT_EQ(twisted_err.find("warning"), std::string::npos) << twisted_err;
}
