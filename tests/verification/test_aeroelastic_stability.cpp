// Hover flap damping of a near-rigid articulated blade against Lock-number theory, by the
// constant-coefficient eigen-analysis (`rotor3d stability`) and by a pitch pulse and its decay
// identified with matrix pencil and moving block (`rotor3d transient`).
// Lock theory with hinge offset e (rigid uniform blade, hinge at the root of the lifting span, no inflow):
//   beta'' + D beta' + nu^2 beta = 0 (time psi), nu^2 = 1 + 3 e / (2 (1 - e)),
//   D = gamma / 8 (1 - e)^3 (1 + e / 3), gamma = rho a c R^4 / I_beta (e.g. Johnson, Helicopter Theory 1980, ch. 9).
#include <gtest/gtest.h>

#include "cli_run.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "rotor3d/solver/floquet.hpp"

namespace {
const std::string kCase = std::string(ROTOR3D_SOURCE_DIR) + "/tests/verification/data/articulated_blade_hover.toml";
nlohmann::json run(const std::string& command, const std::string& out) {
    return rotor3d::testing::runCommand(command, kCase, out);
}
struct Lock {
    double zeta, damped_hz;
};
Lock lockTheory() {
    const double rho = 1.225, a = 6.0, c = 0.08, R = 1.0, e = 0.1, mass_per_length = 500.0 * 0.08 * 0.02, L = 0.9;
    const double I_beta = mass_per_length * L * L * L / 3.0;
    const double gamma = rho * a * c * std::pow(R, 4) / I_beta;
    const double nu = std::sqrt(1.0 + 1.5 * e / (1.0 - e));
    const double D = gamma / 8.0 * std::pow(1.0 - e, 3) * (1.0 + e / 3.0);
    const double zeta = D / (2.0 * nu);
    return {zeta, nu * std::sqrt(1.0 - zeta * zeta) * 600.0 / 60.0};
}
}  // namespace

TEST(AeroelasticStability, HoverFlapDampingMatchesLockTheory) {
    const Lock lock = lockTheory();
    const auto s = run("stability", "out_test_stability");
    const auto& flap = s["modes"][0];
    ASSERT_EQ(flap["label"].get<std::string>(), "flap1");
    const double zeta = flap["damping_ratio"].get<double>(), f = flap["frequency_hz"].get<double>();
    std::printf("eigen-analysis: %.4f Hz, zeta %.5f; Lock theory %.4f Hz, zeta %.5f\n", f, zeta, lock.damped_hz, lock.zeta);
    // 2 % on zeta, 1 % on frequency: trapezoidal blade-element stations (25 planes), exact vs small
    // angles, and the blade's residual flexibility and section thickness (Lock theory: a rigid line).
    EXPECT_NEAR(zeta / lock.zeta, 1.0, 0.02);
    EXPECT_NEAR(f / lock.damped_hz, 1.0, 0.01);
}

TEST(AeroelasticStability, PulseDecayIdentificationAgreesWithEigenAnalysis) {
    const Lock lock = lockTheory();
    const auto t = run("transient", "out_test_pulse");
    ASSERT_TRUE(t.contains("identified_modes"));
    int checked = 0;
    for (const auto& m : t["identified_modes"]) {
        const double zeta = m["damping_ratio"].get<double>(), f = m["frequency_hz"].get<double>();
        std::printf("%s: %.4f Hz, zeta %.5f\n", m["method"].get<std::string>().c_str(), f, zeta);
        // Same tolerances as the eigen-analysis plus the identification error of a 5-cycle decay (noise free).
        EXPECT_NEAR(zeta / lock.zeta, 1.0, 0.025);
        EXPECT_NEAR(f / lock.damped_hz, 1.0, 0.01);
        ++checked;
    }
    EXPECT_EQ(checked, 2);  // matrix pencil and moving block
}

// Forward flight (mu = 0.1): `rotor3d stability` runs the Floquet analysis of the blade's periodic modal
// system; its flap mode against the Floquet exponent of the rigid flapping equation with hinge offset e
// (blade-element theory, lift from the hinge r = e to the tip, no inflow, zero pitch; L = 1 - e):
//   beta'' + D(psi) beta' + K(psi) beta = 0,
//   D = gamma/8 L^3 (L + 4e/3) + gamma/6 mu L^3 sin psi,
//   K = nu^2 + gamma/2 mu cos psi (L^3/3 + e L^2/2 + mu L^2/2 sin psi)
// (for e = 0 the classical gamma/8 (1 + 4/3 mu sin psi), gamma/8 (4/3 mu cos psi + mu^2 sin 2 psi):
// Johnson, Helicopter Theory 1980, ch. 5), solved by rotor3d::floquetAnalysis (verified in test_floquet).
TEST(AeroelasticStability, ForwardFlightFlapFloquetMatchesRigidFlapEquation) {
    const double mu = 0.1, Omega = 600.0 / 60.0 * 2.0 * M_PI, R = 1.0;
    // The hover case with a forward speed mu Omega R.
    std::ifstream in(kCase);
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    const std::string anchor = "inflow = \"none\"";
    ASSERT_NE(text.find(anchor), std::string::npos);
    text.replace(text.find(anchor), anchor.size(), anchor + "\nforward_speed = " + std::to_string(mu * Omega * R));
    const std::string case_path = "articulated_blade_mu01.toml";
    std::ofstream(case_path) << text;
    const auto s = rotor3d::testing::runCommand("stability", case_path, "out_test_stability_mu01");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    const auto& flap = s["modes"][0];
    ASSERT_EQ(flap["label"].get<std::string>(), "flap1");
    // Two identical blades: the flap exponent appears once per multiblade coordinate (collective, differential).
    EXPECT_EQ(flap["multiblade_copies"].get<int>(), 2);

    const double rho = 1.225, a = 6.0, c = 0.08, e = 0.1, mass_per_length = 500.0 * 0.08 * 0.02, L = 0.9;
    const double gamma = rho * a * c * std::pow(R, 4) / (mass_per_length * L * L * L / 3.0);
    const double nu2 = 1.0 + 1.5 * e / (1.0 - e);
    rotor3d::FloquetOptions o;
    o.identification_rows = {0};
    const auto ref = rotor3d::floquetAnalysis(
        [&](double t, Eigen::MatrixXd& A) {
            const double psi = Omega * t;
            const double D = gamma / 8 * L * L * L * (L + 4 * e / 3) + gamma / 6 * mu * L * L * L * std::sin(psi);
            const double K = nu2 + gamma / 2 * mu * std::cos(psi) * (L * L * L / 3 + e * L * L / 2 + mu * L * L / 2 * std::sin(psi));
            A << 0.0, 1.0, -Omega * Omega * K, -Omega * D;
        },
        2, 2 * M_PI / Omega, o);
    ASSERT_EQ(ref.exponents.size(), 1u);
    const double zeta = flap["damping_ratio"].get<double>(), f = flap["frequency_hz"].get<double>();
    const double sigma = flap["decay_rate_per_s"].get<double>();
    std::printf("Floquet (3D): %.4f Hz, zeta %.5f, sigma %.4f 1/s; rigid flap equation %.4f Hz, zeta %.5f, sigma %.4f 1/s\n", f, zeta,
                sigma, ref.exponents[0].frequency_hz, ref.exponents[0].damping_ratio, ref.exponents[0].decay_rate);
    // The hover tolerances (2 % zeta, 1 % frequency: stations, exact angles, residual flexibility); the
    // periodic coefficients are resolved exactly by the 72 azimuth samples (a few harmonics only).
    EXPECT_NEAR(zeta / ref.exponents[0].damping_ratio, 1.0, 0.02);
    EXPECT_NEAR(sigma / ref.exponents[0].decay_rate, 1.0, 0.02);
    EXPECT_NEAR(f / ref.exponents[0].frequency_hz, 1.0, 0.01);
    // The fixed-frame cyclic frequencies are the rotating one -+ 1/rev.
    EXPECT_NEAR(flap["fixed_frame"]["regressing_hz"].get<double>(), std::abs(f - 10.0), 1e-9);
    EXPECT_NEAR(flap["fixed_frame"]["progressing_hz"].get<double>(), f + 10.0, 1e-9);
    std::filesystem::remove(case_path);
}

// The hover march starts at the static aeroelastic equilibrium ([stability] hover_start = "static", the default):
// it must give the modes of the march that settles the start transient from the centrifugal state, in the minimum
// two revolutions. Seed 000's one-path rotor at theta_75 = 4 deg (pitched at the hub, twisted, 4 deg precone). The
// reference march runs to a 1e-9 periodic change (30 revolutions); with the file's 6 revolutions the settled thrust
// is still 5e-4 off and lag1 3e-6 (the inflow follows the thrust of the previous revolution). Tolerances: the static
// start converges to 1e-7 (state) and the reference to 1e-9 per revolution; measured 1e-7 on thrust, 5e-8 on lag1.
TEST(AeroelasticStability, HoverStaticStartGivesTheSettledMarchModes) {
    const std::string example = std::string(ROTOR3D_SOURCE_DIR) + "/examples/bearingless_itr/stability_hover.toml";
    std::stringstream buffer;
    buffer << std::ifstream(example).rdbuf();
    std::string text = buffer.str();
    const std::string from = "revolutions = 6\n";
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), "revolutions = 30\nperiodic_tolerance = 1e-9\n");
    const std::string static_case = "stability_hover_static.toml", centrifugal_case = "stability_hover_centrifugal.toml";
    std::ofstream(static_case) << text;
    std::ofstream(centrifugal_case) << text << "\n[stability]\nhover_start = \"centrifugal\"\n";
    const auto fixed = rotor3d::testing::runCommand("stability", static_case, "out_test_static_start");
    const auto marched = rotor3d::testing::runCommand("stability", centrifugal_case, "out_test_centrifugal_start");
    EXPECT_EQ(fixed["hover_start"]["kind"].get<std::string>(), "static");
    EXPECT_GT(fixed["hover_start"]["passes"].get<int>(), 1);
    EXPECT_EQ(fixed["revolutions"].get<int>(), 2);
    EXPECT_EQ(marched["hover_start"]["kind"].get<std::string>(), "centrifugal");
    EXPECT_GT(marched["revolutions"].get<int>(), 6);
    ASSERT_EQ(fixed["modes"].size(), marched["modes"].size());
    for (std::size_t k = 0; k < fixed["modes"].size(); ++k) {
        const auto &a = fixed["modes"][k], &b = marched["modes"][k];
        EXPECT_EQ(a["label"], b["label"]);
        std::printf("%-6s static start %.7f Hz %.7f | settled march %.7f Hz %.7f\n", a["label"].get<std::string>().c_str(),
                    a["frequency_hz"].get<double>(), a["damping_ratio"].get<double>(), b["frequency_hz"].get<double>(),
                    b["damping_ratio"].get<double>());
        EXPECT_NEAR(a["frequency_hz"].get<double>() / b["frequency_hz"].get<double>(), 1.0, 1e-6);
        EXPECT_NEAR(a["damping_ratio"].get<double>(), b["damping_ratio"].get<double>(), 1e-6);
    }
    std::printf("thrust: static start %.7f N, settled march %.7f N (%d revolutions)\n", fixed["thrust_n"].get<double>(),
                marched["thrust_n"].get<double>(), marched["revolutions"].get<int>());
    EXPECT_NEAR(fixed["thrust_n"].get<double>() / marched["thrust_n"].get<double>(), 1.0, 1e-6);
}
