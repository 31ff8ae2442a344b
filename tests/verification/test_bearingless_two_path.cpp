// The ITR bearingless rotor blade of seed 000 with its two root load paths as separate solids
// (examples/bearingless_itr/bearingless_two_path.toml): flexbeam (Table 4 elements 4, 3) inside the
// torque tube (6, 5), joined at the clevis, tube on the pitch link and snubber. Non-rotating frequencies
// against the measured Table 2, and the rotating modes at the test's 817 rpm (CalculiX peer: test_bearingless_ccx).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "labelled_frequencies.hpp"
#include "rotor3d/io/case_file.hpp"
#include "rotor3d/io/model.hpp"

using namespace rotor3d;

namespace {
std::map<std::string, double> frequencies(const CaseFile& c, double rpm) { return rotor3d::testing::labelledFrequencies(c, rpm); }
const std::string kCase = std::string(ROTOR3D_SOURCE_DIR) + "/examples/bearingless_itr/bearingless_two_path.toml";
}  // namespace

TEST(BearinglessTwoPath, NonRotatingFrequenciesMatchTable2) {
    // Table 2 (measured, averaged over 4 blades) and the tolerance of each mode:
    // - flap1, lag1, flap2 (root-dominated): 3 % = the section-mesh error (0.8 % to the 4x finer mesh of
    //   docs/verification.md) plus the idealization of Table 4's beam properties as rectangular solids;
    // - flap3, lag2 (blade-dominated): 12 %: Table 4 gives the blade as two uniform beam elements, and
    //   the equivalent rectangle cannot carry its real mass and stiffness distribution (Figs. 6-9);
    // - torsion1: 0.5 %: the pitch-link stiffness (not in seed 000) was fitted to it, so this only
    //   guards the fit (bearingless_equivalent.py --two-path).
    // - lag1: 4 %: with Table 1's 14 deg pretwist the blade sits pitched on the untwisted flexbeam, and its soft flap
    //   stiffness (EI_lag / EI_flap = 17-18 in Table 4) enters its in-plane bending (1 / (cos^2/EI_lag + sin^2/EI_flap)
    //   = 0.50 EI_lag at 14 deg): lag1 moves -3.3 % from the straight model's 7.904 Hz. The seed does not say relative
    //   to what the 14 deg are measured (Fig. 5 is not in the text), so the 3.3 % is geometric uncertainty on top of
    //   the 0.8 % mesh error: 4 %.
    const std::map<std::string, std::pair<double, double>> measured = {
        {"flap1", {3.13, 0.03}}, {"lag1", {7.90, 0.04}}, {"flap2", {18.52, 0.03}},
        {"flap3", {55.56, 0.12}}, {"torsion1", {60.05, 0.005}}, {"lag2", {73.94, 0.12}}};
    // The model carries Table 1's blade geometry (14 deg pretwist over the clevis, -8 deg linear twist, 2 deg sweep
    // back); the same case straight and untwisted (the geometry keys zeroed) shows how much each mode moves.
    const CaseFile twisted = readCaseFile(kCase);
    CaseFile straight = twisted;
    for (BoxSegment& g : straight.mesh.box.segments) g.twist_deg = g.pretwist_deg = g.sweep_deg = 0.0;
    auto f = frequencies(twisted, 0.0);
    const auto f0 = frequencies(straight, 0.0);
    for (const auto& [mode, m] : measured) {
        ASSERT_TRUE(f.count(mode)) << mode;
        std::printf("%-9s measured %6.2f Hz, two-path %7.3f Hz (%+.1f %%); straight, untwisted %7.3f Hz (twist and sweep %+.2f %%)\n",
                    mode.c_str(), m.first, f[mode], 100.0 * (f[mode] / m.first - 1.0), f0.at(mode), 100.0 * (f[mode] / f0.at(mode) - 1.0));
        EXPECT_NEAR(f[mode] / m.first, 1.0, m.second) << mode;
    }
}

TEST(BearinglessTwoPath, RotatingModesAt817Rpm) {
    const double rpm = 817.0, rev = rpm / 60.0;
    CaseFile c = readCaseFile(kCase);
    c.rotor.rpm = rpm;
    const auto f0 = frequencies(c, 0.0), f = frequencies(c, rpm);
    const double flap = f.at("flap1") / rev, lag = f.at("lag1") / rev;
    // Southwell coefficients omega^2 = omega_0^2 + K Omega^2.
    const double k_flap = (std::pow(f.at("flap1"), 2) - std::pow(f0.at("flap1"), 2)) / (rev * rev);
    const double k_lag = (std::pow(f.at("lag1"), 2) - std::pow(f0.at("lag1"), 2)) / (rev * rev);
    std::printf("817 rpm: flap1 %.3f Hz (%.3f/rev), lag1 %.3f Hz (%.3f/rev), torsion1 %.2f Hz; Southwell flap %.3f, lag %.3f\n",
                f.at("flap1"), flap, f.at("lag1"), lag, f.at("torsion1"), k_flap, k_lag);
    // A soft-inplane hingeless rotor (seed 000: bearingless rotors "are designed as soft-inplane rotors"):
    // lag below 1/rev, flap just above 1/rev.
    EXPECT_GT(lag, 0.5);
    EXPECT_LT(lag, 0.8);
    EXPECT_GT(flap, 1.0);
    EXPECT_LT(flap, 1.2);
    // Rigid blade on offset hinges (Johnson, Helicopter Theory, sec. 9.2): K_lag = K_flap - 1; the elastic
    // blade's stiffening differs by the bending share of its tension: within 0.05.
    EXPECT_NEAR(k_lag, k_flap - 1.0, 0.05);
}
