// `rotor3d stability` with fixed-frame states on the articulated near-rigid Lock-number blade
// (tests/verification/data/articulated_blade_*.toml; rigid flap with hinge offset e = 0.1, lift from the
// hinge to the tip, no tip loss):
// - gimbal (shaft-free), 3 blades, hover, zero collective: the blade-body inertia integrals of the 3D mesh
//   against the closed forms of the uniform box (rotor tilt inertia N/2 (J_xx + J_yy) about the pivot,
//   polar inertia N J_zz), and the collective flap (no hub moment in hover: decoupled from the body)
//   against Lock theory, as shaft-fixed;
// - dynamic inflow, 2 blades, 4 deg collective: the collective flap coupled with the Pitt-Peters uniform
//   state lambda_0 against the 3-state theory (time psi; Pitt & Peters 1981; Peters & HaQuang 1988):
//     beta** + D beta* + nu^2 beta = -gamma/2 K_l dl,       K_l = L^3/3 + e L^2/2,  D = gamma/8 L^3 (L + 4e/3)
//     M_00 dl* + 4 lambda dl = dC_T = -(sigma a / 2) ((1 - e^2)/2 dl + K_l beta*)
//   (hover: V_m = 2 lambda, Ltilde_00 = 1/2, M_00 = 128 / (75 pi)), lambda the steady uniform inflow.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <vector>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <tuple>

#include "cli_run.hpp"

namespace {
const std::string kData = std::string(ROTOR3D_SOURCE_DIR) + "/tests/verification/data/";
// The Lock-number blade of test_aeroelastic_stability.
constexpr double kRho = 1.225, kA = 6.0, kC = 0.08, kR = 1.0, kE = 0.1, kMassPerLength = 500.0 * 0.08 * 0.02, kL = 0.9;
constexpr double kOmega = 600.0 / 60.0 * 2.0 * M_PI;
double lockNumber() { return kRho * kA * kC * std::pow(kR, 4) / (kMassPerLength * kL * kL * kL / 3.0); }
double flapDamping() { return lockNumber() / 8.0 * kL * kL * kL * (kL + 4.0 * kE / 3.0); }
double nu2() { return 1.0 + 1.5 * kE / (1.0 - kE); }

const nlohmann::json* findMode(const nlohmann::json& s, const std::string& label, const std::string& coordinate) {
    for (const auto& m : s["modes"])
        if (m["label"] == label && m["coordinate"] == coordinate) return &m;
    return nullptr;
}
}  // namespace

TEST(RotorSystemCli, GimbalInertiaIntegralsAndDecoupledCollectiveFlap) {
    const auto s = rotor3d::testing::runCommand("stability", kData + "articulated_blade_gimbal.toml", "out_test_gimbal");
    ASSERT_EQ(s["analysis"].get<std::string>(), "multiblade_eigen");
    const auto& g = s["rotor_system"]["gimbal"];
    // Box x in [0.1, 1.0] (axis at x = 0), chord b = 0.08, thickness t = 0.02, density 500, pivot h = 0.4 below.
    const double x0 = 0.1, x1 = 1.0, b = 0.08, t = 0.02, h = 0.4, N = 3;
    const double m = 500.0 * (x1 - x0) * b * t;
    const double x2 = (x1 * x1 * x1 - x0 * x0 * x0) / (3.0 * (x1 - x0));  // mean x^2
    const double Jxx = m * (b * b / 12 + t * t / 12 + h * h), Jyy = m * (x2 + t * t / 12 + h * h), Jzz = m * (x2 + b * b / 12);
    std::printf("mesh: mass %.6f kg, tilt %.6f, polar %.6f kg m^2; closed form %.6f, %.6f, %.6f\n", g["blade_mass_kg"].get<double>(),
                g["rotor_tilt_inertia_kgm2"].get<double>(), g["rotor_polar_inertia_kgm2"].get<double>(), m, N / 2 * (Jxx + Jyy), N * Jzz);
    // Hex27 quadrature integrates the quadratic moments exactly; the remainder is the centrifugal stretch of
    // the steady state (strain ~ rho Omega^2 L^2 / E ~ 1e-7).
    EXPECT_NEAR(g["blade_mass_kg"].get<double>() / m, 1.0, 1e-12);
    EXPECT_NEAR(g["rotor_tilt_inertia_kgm2"].get<double>() / (N / 2 * (Jxx + Jyy)), 1.0, 1e-5);
    EXPECT_NEAR(g["rotor_polar_inertia_kgm2"].get<double>() / (N * Jzz), 1.0, 1e-5);
    // Collective flap: Lock theory (the shaft-fixed tolerances of test_aeroelastic_stability: 2 % zeta, 1 % frequency).
    const nlohmann::json* flap = findMode(s, "flap1", "collective");
    ASSERT_NE(flap, nullptr);
    const double zeta_lock = flapDamping() / (2.0 * std::sqrt(nu2()));
    const double f_lock = std::sqrt(nu2()) * std::sqrt(1.0 - zeta_lock * zeta_lock) * 10.0;
    std::printf("collective flap %.4f Hz zeta %.5f; Lock theory %.4f Hz zeta %.5f\n", (*flap)["frequency_hz"].get<double>(),
                (*flap)["damping_ratio"].get<double>(), f_lock, zeta_lock);
    EXPECT_NEAR((*flap)["damping_ratio"].get<double>() / zeta_lock, 1.0, 0.02);
    EXPECT_NEAR((*flap)["frequency_hz"].get<double>() / f_lock, 1.0, 0.01);
    int body_modes = 0;
    for (const auto& mode : s["modes"]) body_modes += mode["kind"] == "body";
    EXPECT_EQ(body_modes, 2);
}

TEST(RotorSystemCli, DynamicInflowCollectiveFlapAgainstThreeStateTheory) {
    const auto s = rotor3d::testing::runCommand("stability", kData + "articulated_blade_dynamic_inflow.toml", "out_test_dynamic_inflow");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    const double lambda = s["inflow_state"][0].get<double>();
    ASSERT_GT(lambda, 0.01);
    const double gamma = lockNumber(), D = flapDamping(), Kl = kL * kL * kL / 3 + kE * kL * kL / 2;
    const double sigma = 2 * kC / (M_PI * kR), M00 = 128.0 / (75.0 * M_PI);
    Eigen::Matrix3d A;
    A << 0, 1, 0, -nu2(), -D, -gamma / 2 * Kl, 0, -(sigma * kA / 2) * Kl / M00, (-4 * lambda - sigma * kA / 2 * (1 - kE * kE) / 2) / M00;
    const Eigen::Vector3cd roots = Eigen::EigenSolver<Eigen::Matrix3d>(A).eigenvalues() * kOmega;
    std::complex<double> flap_root, inflow_root;
    for (int i = 0; i < 3; ++i) (std::abs(roots[i].imag()) > 1.0 ? flap_root : inflow_root) = roots[i];
    const nlohmann::json* flap = findMode(s, "flap1", "collective");
    ASSERT_NE(flap, nullptr);
    const double sigma_flap = (*flap)["decay_rate_per_s"].get<double>(), f = (*flap)["frequency_hz"].get<double>();
    const double zeta = (*flap)["damping_ratio"].get<double>(), zeta_ref = -flap_root.real() / std::abs(flap_root);
    // The inflow root: the real mode with the largest inflow share.
    double inflow_decay = 0.0, best = -1.0;
    for (const auto& m : s["modes"])
        if (m["frequency_hz"].get<double>() < 1e-9 && m["inflow_fraction"].get<double>() > best) {
            best = m["inflow_fraction"].get<double>();
            inflow_decay = m["decay_rate_per_s"].get<double>();
        }
    const double c = sigma * kA / (16 * lambda);
    std::printf("lambda %.5f; collective flap %.4f Hz zeta %.5f decay %.4f 1/s vs 3-state theory %.4f Hz zeta %.5f decay %.4f 1/s; "
                "inflow root %.3f vs %.3f 1/s (quasi-steady limit factor on gamma (1 + c/9)/(1 + c) = %.4f, c = %.4f)\n",
                lambda, f, zeta, sigma_flap, std::abs(flap_root.imag()) / (2 * M_PI), zeta_ref, flap_root.real(), inflow_decay,
                inflow_root.real(), (1 + c / 9) / (1 + c), c);
    // The Lock-test tolerances (2 % on zeta and decay, 1 % on frequency): stations, exact angles, coning.
    EXPECT_NEAR(zeta / zeta_ref, 1.0, 0.02);
    EXPECT_NEAR(sigma_flap / flap_root.real(), 1.0, 0.02);
    EXPECT_NEAR(f / (std::abs(flap_root.imag()) / (2 * M_PI)), 1.0, 0.01);
    EXPECT_NEAR(inflow_decay / inflow_root.real(), 1.0, 0.02);
    // Dynamic inflow lowers the collective flap damping below the frozen-inflow Lock value.
    EXPECT_LT(zeta, flapDamping() / (2.0 * std::sqrt(nu2())));
}

namespace {

// Runs `stability` on a case text expected to be an input error (exit 2); returns its error message.
std::string stabilityInputError(const std::string& text, const std::string& name) {
    const std::string case_path = name + ".toml";
    std::ofstream(case_path) << text;
    const std::string cmd = std::string(ROTOR3D_BINARY) + " stability " + case_path + " --quiet --out out_" + name + " 2> " + name + ".err";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::ifstream err(name + ".err");
    std::stringstream message;
    message << err.rdbuf();
    std::filesystem::remove(case_path);
    return message.str();
}

std::string gimbalCaseText() {
    std::ifstream in(kData + "articulated_blade_gimbal.toml");
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

}  // namespace

TEST(RotorSystemCli, GimbalWithoutStiffnessIsAnInputError) {
    std::string text = gimbalCaseText();
    for (const std::string key : {"pitch_frequency_hz = 4.0\n", "roll_frequency_hz = 6.0\n"}) text.erase(text.find(key), key.size());
    const std::string message = stabilityInputError(text, "gimbal_bad");
    EXPECT_NE(message.find("body.roll_frequency_hz"), std::string::npos) << message;
}

TEST(RotorSystemCli, UnknownFloquetIntegratorIsAnInputError) {
    const std::string message = stabilityInputError(gimbalCaseText() + "\n[stability]\nfloquet_integrator = \"euler\"\n", "integrator_bad");
    EXPECT_NE(message.find("stability.floquet_integrator"), std::string::npos) << message;
    EXPECT_NE(message.find("magnus4"), std::string::npos) << message;
}

// Dissimilar blades ([stability] blade_frequency_scale, blade_damping_ratio, mistuned_modes) on the 2-bladed Lock-number
// blade in hover: without fixed-frame states the blades stay uncoupled, so each keeps its own flap mode. Blade 1's flap
// stiffness (centrifugal, nu^2 Omega^2) is scaled by s^2 = 1.05^2 and it gets 2 % structural damping: Lock theory
// gives it frequency s nu Omega and damping ratio zeta_Lock / s + 0.02 (the aerodynamic damping is unchanged), blade 0
// keeps Lock's values.
TEST(RotorSystemCli, DissimilarBladesKeepTheirOwnFlapModes) {
    std::filesystem::create_directories("out_test_dissimilar");
    const std::string case_path = "out_test_dissimilar/dissimilar.toml";
    std::filesystem::copy_file(kData + "articulated_blade_hover.toml", case_path, std::filesystem::copy_options::overwrite_existing);
    std::ofstream(case_path, std::ios::app) << "\n[stability]\nblade_frequency_scale = [1.0, 1.05]\nblade_damping_ratio = [0.0, 0.02]\n"
                                               "mistuned_modes = [\"flap1\"]\n";
    const auto s = rotor3d::testing::runCommand("stability", case_path, "out_test_dissimilar");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    EXPECT_DOUBLE_EQ(s["rotor_system"]["integrated_revolutions"].get<double>(), 1.0);
    std::vector<std::pair<double, double>> flap;  // (frequency, damping ratio), rotating frame
    for (const auto& m : s["modes"])
        if (m["label"] == "flap1" && m["kind"] == "blade") flap.emplace_back(m["frequency_hz"].get<double>(), m["damping_ratio"].get<double>());
    ASSERT_EQ(flap.size(), 2u);
    std::sort(flap.begin(), flap.end());
    const double zeta = flapDamping() / (2.0 * std::sqrt(nu2())), f = std::sqrt(nu2()) * 10.0;
    const double zeta1 = zeta / 1.05 + 0.02, f1 = 1.05 * f;
    std::printf("blade 0 flap %.4f Hz zeta %.5f (Lock %.4f, %.5f); blade 1 %.4f Hz zeta %.5f (%.4f, %.5f)\n", flap[0].first, flap[0].second,
                f * std::sqrt(1 - zeta * zeta), zeta, flap[1].first, flap[1].second, f1 * std::sqrt(1 - zeta1 * zeta1), zeta1);
    // The shaft-fixed tolerances of the Lock tests (2 % zeta, 1 % frequency).
    EXPECT_NEAR(flap[0].second / zeta, 1.0, 0.02);
    EXPECT_NEAR(flap[1].second / zeta1, 1.0, 0.02);
    EXPECT_NEAR(flap[0].first / (f * std::sqrt(1 - zeta * zeta)), 1.0, 0.01);
    EXPECT_NEAR(flap[1].first / (f1 * std::sqrt(1 - zeta1 * zeta1)), 1.0, 0.01);
    // One value per blade, and known mode labels: input errors.
    std::filesystem::copy_file(kData + "articulated_blade_hover.toml", case_path, std::filesystem::copy_options::overwrite_existing);
    std::ofstream(case_path, std::ios::app) << "\n[stability]\nblade_damping_ratio = [0.0, 0.02, 0.01]\n";
    const std::string run = std::string(ROTOR3D_BINARY) + " stability " + case_path + " --quiet --threads 1 --out out_test_dissimilar/bad";
    int status = std::system((run + " 2> out_test_dissimilar/err.txt").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::filesystem::copy_file(kData + "articulated_blade_hover.toml", case_path, std::filesystem::copy_options::overwrite_existing);
    std::ofstream(case_path, std::ios::app) << "\n[stability]\nblade_damping_ratio = [0.0, 0.02]\nmistuned_modes = [\"lag7\"]\n";
    status = std::system((run + " 2> out_test_dissimilar/err.txt").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2);
}

// Blades with their own model ([[blade]] overlays): blade 1 of the 2-bladed Lock-number rotor in hover gets its own
// material (density / 1.1: Lock number x 1.1) and a flap spring k at its root joint. Without fixed-frame states the
// blades stay uncoupled, so each keeps its own flap mode, and Lock theory with the spring gives blade 1
// nu1^2 = nu^2 + k / (I_beta1 Omega^2) and damping ratio 1.1 D / (2 nu1) (D the Lock damping of blade 0).
TEST(RotorSystemCli, BladesWithTheirOwnMaterialAndRootSpringKeepLockTheory) {
    const std::string dir = "out_test_own_blades";
    std::filesystem::create_directories(dir);
    const std::string case_path = dir + "/own.toml";
    std::filesystem::copy_file(kData + "articulated_blade_hover.toml", case_path, std::filesystem::copy_options::overwrite_existing);
    const double k = 20.0;  // N m / rad
    std::ofstream(case_path, std::ios::app) << "\n[[blade]]\n\n[[blade]]\noverlay = \"lighter.toml\"\n";
    // A new material (appended by name) used by the overlay's [mesh], and a spring merged into the base [root.flap] (free = true kept).
    std::ofstream(dir + "/lighter.toml") << "[[material]]\nname = \"lighter\"\nkind = \"isotropic\"\nE = 7e11\nnu = 0.3\ndensity = "
                                         << fmt::format("{:.17g}", 500.0 / 1.1) << "\n\n[mesh]\nmaterial = \"lighter\"\n\n[root.flap]\nstiffness = " << k << "\n";
    const auto s = rotor3d::testing::runCommand("stability", case_path, dir + "/out");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    ASSERT_EQ(s["rotor_system"]["own_blades"].size(), 2u);
    const nlohmann::json* flap[2] = {nullptr, nullptr};
    for (const auto& m : s["modes"])
        if (m["label"] == "flap1" && m["kind"] == "blade") flap[m["blade"].get<int>()] = &m;
    ASSERT_TRUE(flap[0] && flap[1]);
    const double I_beta1 = kMassPerLength / 1.1 * kL * kL * kL / 3.0;
    const double nu1 = std::sqrt(nu2() + k / (I_beta1 * kOmega * kOmega));
    const double zeta0 = flapDamping() / (2.0 * std::sqrt(nu2())), zeta1 = 1.1 * flapDamping() / (2.0 * nu1);
    const double f0 = std::sqrt(nu2()) * 10.0 * std::sqrt(1 - zeta0 * zeta0), f1 = nu1 * 10.0 * std::sqrt(1 - zeta1 * zeta1);
    const double z[2] = {(*flap[0])["damping_ratio"].get<double>(), (*flap[1])["damping_ratio"].get<double>()};
    const double f[2] = {(*flap[0])["frequency_hz"].get<double>(), (*flap[1])["frequency_hz"].get<double>()};
    std::printf("blade 0 flap %.4f Hz zeta %.5f (Lock %.4f, %.5f); blade 1 %.4f Hz zeta %.5f (%.4f, %.5f)\n", f[0], z[0], f0, zeta0, f[1], z[1],
                f1, zeta1);
    // The shaft-fixed tolerances of the Lock tests (2 % zeta, 1 % frequency) ...
    EXPECT_NEAR(z[0] / zeta0, 1.0, 0.02);
    EXPECT_NEAR(z[1] / zeta1, 1.0, 0.02);
    EXPECT_NEAR(f[0] / f0, 1.0, 0.01);
    EXPECT_NEAR(f[1] / f1, 1.0, 0.01);
    // ... and blade 1 against blade 0, where the mesh's common discretization error cancels: the spring and the
    // Lock number change frequency and damping by 1.3 % and 9 %, resolved to 0.2 %.
    EXPECT_NEAR((z[1] / z[0]) / (zeta1 / zeta0), 1.0, 0.002);
    EXPECT_NEAR((f[1] / f[0]) / (f1 / f0), 1.0, 0.002);
    EXPECT_GT((*flap[1])["blade_share"].get<double>(), 0.99);
    // Blade 1's own rotating modes are reported with its overlay.
    EXPECT_EQ(s["rotor_system"]["own_blades"][1]["overlay"].get<std::string>(), (std::filesystem::path(dir) / "lighter.toml").string());
}

// A [[blade]] overlay that restates the case's own blade gives the identical-blade rotor: the gimballed 3-bladed
// rotor's modes from the Floquet analysis of the (formally dissimilar) rotor over one revolution equal those of the
// multiblade eigen-analysis (the same linearization; the Floquet tolerance 1e-8 per step bounds the difference).
TEST(RotorSystemCli, OwnBladesEqualToTheCaseGiveTheIdenticalRotor) {
    const std::string dir = "out_test_own_same";
    std::filesystem::create_directories(dir);
    const auto identical = rotor3d::testing::runCommand("stability", kData + "articulated_blade_gimbal.toml", dir + "/identical");
    const std::string case_path = dir + "/same.toml";
    std::filesystem::copy_file(kData + "articulated_blade_gimbal.toml", case_path, std::filesystem::copy_options::overwrite_existing);
    std::ofstream(case_path, std::ios::app) << "\n[[blade]]\n\n[[blade]]\noverlay = \"restated.toml\"\n\n[[blade]]\n";
    std::ofstream(dir + "/restated.toml") << "[[material]]\nname = \"light_stiff\"\ndensity = 500.0\n";
    const auto own = rotor3d::testing::runCommand("stability", case_path, dir + "/own");
    ASSERT_EQ(identical["analysis"].get<std::string>(), "multiblade_eigen");
    ASSERT_EQ(own["analysis"].get<std::string>(), "floquet");
    ASSERT_EQ(own["modes"].size(), identical["modes"].size());
    for (std::size_t i = 0; i < own["modes"].size(); ++i) {
        const auto &a = own["modes"][i], &b = identical["modes"][i];
        EXPECT_EQ(a["label"], b["label"]) << i;
        EXPECT_EQ(a["coordinate"], b["coordinate"]) << i;
        EXPECT_NEAR(a["frequency_hz"].get<double>(), b["frequency_hz"].get<double>(), 1e-6 * b["frequency_hz"].get<double>()) << i;
        EXPECT_NEAR(a["damping_ratio"].get<double>(), b["damping_ratio"].get<double>(), 1e-6) << i;
    }
    EXPECT_NEAR(own["rotor_system"]["gimbal"]["rotor_tilt_inertia_kgm2"].get<double>(),
                identical["rotor_system"]["gimbal"]["rotor_tilt_inertia_kgm2"].get<double>(), 1e-12);
}

// Bad [[blade]] input: exit 2 and a message naming the file, line and key.
TEST(RotorSystemCli, BadBladeOverlaysAreInputErrors) {
    const std::string dir = "out_test_own_bad";
    std::filesystem::create_directories(dir);
    auto run = [&](const std::string& blades, const std::string& overlay_text) {
        const std::string case_path = dir + "/case.toml";
        std::filesystem::copy_file(kData + "articulated_blade_gimbal.toml", case_path, std::filesystem::copy_options::overwrite_existing);
        std::ofstream(case_path, std::ios::app) << "\n" << blades;
        std::ofstream(dir + "/overlay.toml") << overlay_text;
        const std::string cmd = std::string(ROTOR3D_BINARY) + " stability " + case_path + " --quiet --threads 1 --out " + dir + "/o 2> " + dir + "/err.txt";
        const int status = std::system(cmd.c_str());
        std::ifstream err(dir + "/err.txt");
        std::stringstream ss;
        ss << err.rdbuf();
        return std::make_pair(WEXITSTATUS(status), ss.str());
    };
    const std::string three = "[[blade]]\n[[blade]]\noverlay = \"overlay.toml\"\n[[blade]]\n";
    auto [code, msg] = run(three, "[aero]\nblades = 3\n");  // not a blade property
    EXPECT_EQ(code, 2);
    EXPECT_NE(msg.find("overlay.toml:1: key 'aero'"), std::string::npos) << msg;
    std::tie(code, msg) = run(three, "[[material]]\nname = \"light_stiff\"\n\ndensity = -5.0\n");  // the overlay's own line
    EXPECT_EQ(code, 2);
    EXPECT_NE(msg.find("overlay.toml:4: key 'material[0].density'"), std::string::npos) << msg;
    std::tie(code, msg) = run("[[blade]]\n[[blade]]\n", "");  // 2 tables for 3 blades
    EXPECT_EQ(code, 2);
    EXPECT_NE(msg.find("key 'blade': 2 [[blade]] tables for 3 blades"), std::string::npos) << msg;
    std::tie(code, msg) = run("[[blade]]\n[[blade]]\noverlay = \"missing.toml\"\n[[blade]]\n", "");
    EXPECT_EQ(code, 2);
    EXPECT_NE(msg.find("key 'blade[1].overlay': file not found"), std::string::npos) << msg;
}

// Forward flight (mu = 0.2, no inflow) with blades of their own: uncoupled, each blade's Floquet modes of the rotor
// system (marched and linearized per blade about every azimuth) must be those of the isolated-blade forward-flight
// Floquet analysis (a separate implementation: forwardFlightAeroelasticModes) of a case holding that blade alone.
// Blade 1: density / 1.1 and a 20 N m/rad flap spring, by overlay in the rotor and written into its own case.
TEST(RotorSystemCli, OwnBladesInForwardFlightMatchTheirIsolatedBladeFloquet) {
    const std::string dir = "out_test_own_forward";
    std::filesystem::create_directories(dir);
    std::ifstream in(kData + "articulated_blade_hover.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    auto replaced = [](std::string text, const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? text : text.replace(at, from.size(), to);
    };
    const std::string forward = replaced(ss.str(), "inflow = \"none\"", fmt::format("inflow = \"none\"\nforward_speed = {:.17g}", 0.2 * kOmega * kR));
    const std::string density = fmt::format("{:.17g}", 500.0 / 1.1);
    std::ofstream(dir + "/blade0.toml") << forward;
    std::ofstream(dir + "/blade1.toml") << replaced(replaced(forward, "density = 500.0", "density = " + density), "free = true",
                                                    "free = true\nstiffness = 20.0");
    std::ofstream(dir + "/rotor.toml") << forward << "\n[[blade]]\n\n[[blade]]\noverlay = \"lighter.toml\"\n";
    std::ofstream(dir + "/lighter.toml") << "[[material]]\nname = \"light_stiff\"\ndensity = " << density << "\n\n[root.flap]\nstiffness = 20.0\n";
    const auto rotor = rotor3d::testing::runCommand("stability", dir + "/rotor.toml", dir + "/o_rotor");
    for (int b = 0; b < 2; ++b) {
        const auto alone = rotor3d::testing::runCommand("stability", dir + "/blade" + std::to_string(b) + ".toml", dir + "/o_" + std::to_string(b));
        const nlohmann::json *mine = nullptr, *reference = nullptr;
        for (const auto& m : rotor["modes"])
            if (m["label"] == "flap1" && m["blade"] == b) mine = &m;
        for (const auto& m : alone["modes"])
            if (m["label"] == "flap1") reference = &m;
        ASSERT_TRUE(mine && reference) << b;
        std::printf("blade %d flap1: rotor system %.6f Hz zeta %.6f, isolated blade %.6f Hz zeta %.6f\n", b, (*mine)["frequency_hz"].get<double>(),
                    (*mine)["damping_ratio"].get<double>(), (*reference)["frequency_hz"].get<double>(), (*reference)["damping_ratio"].get<double>());
        // The session-8 forward-flight peer tolerances of the isolated-blade path (2.5e-4 relative frequency); damping
        // 1e-3 (the decay rate tolerance 0.02 1/s of those tests is 2.5e-4 in damping ratio at 10.7 Hz: 4x margin).
        EXPECT_NEAR((*mine)["frequency_hz"].get<double>() / (*reference)["frequency_hz"].get<double>(), 1.0, 2.5e-4) << b;
        EXPECT_NEAR((*mine)["damping_ratio"].get<double>(), (*reference)["damping_ratio"].get<double>(), 1e-3) << b;
    }
}
