// `rotor3d stability` shaft-free in forward flight against an independent peer computation (issue 9).
// Case tests/verification/data/rotor_body_ff_gimbal.toml: 3 near-rigid articulated blades (box 0.9 x 0.08 x 0.02 m,
// E = 7e11 Pa, coincident flap / lag hinges at e = 0.1 R, lag spring 25 N m/rad and damper 0.5 N m s/rad) on a
// gimbal body (pitch 4 Hz / roll 6 Hz with the rotor as rigid masses, 2 %, pivot 0.4 m below the hub), 600 rpm,
// 6 deg collective, fixed controls (the cyclic nulling the 1/rev flap, or zero cyclic: 2.9 deg of 1/rev flapping), uniform
// inflow, quasi-steady strip theory (a = 6, cd0 = 0.01).
// Peer: scripts/rotor_body_floquet_reference.py, written from the equations (rigid bodies on the exact 4x4
// kinematic chain gimbal -> hub -> hinge -> blade, generalized d'Alembert forces, strip theory at the 3/4 chord),
// the blade's periodic equilibrium by shooting, the N-blade + body system linearized about it, the transition
// matrix over one whole revolution by RK4 (rotor3d: 1/N rev with the blade shift, Magnus), its own mode
// identification. The peer's numbers are stored below with the command that produced them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {
const std::string kData = std::string(ROTOR3D_SOURCE_DIR) + "/tests/verification/data/";

struct PeerMode {
    const char* kind;
    const char* label;
    const char* coordinate;
    double frequency_hz;  // rotating frame for blade modes, fixed frame for body modes (as rotor3d's frequency_hz)
    double decay_rate;    // Re s, 1/s
};

const nlohmann::json* findMode(const nlohmann::json& s, const PeerMode& p) {
    for (const auto& m : s["modes"])
        if (m["kind"] == p.kind && m["label"] == p.label && m["coordinate"] == p.coordinate) return &m;
    return nullptr;
}

// Every peer mode must be found (kind, label, multiblade coordinate) with its decay rate within decay_tol (1/s)
// and its frequency within frequency_tol (relative).
void compareWithPeer(const nlohmann::json& s, const std::vector<PeerMode>& peer, double decay_tol, double frequency_tol) {
    ASSERT_EQ(s["modes"].size(), peer.size());
    for (const PeerMode& p : peer) {
        const nlohmann::json* m = findMode(s, p);
        ASSERT_NE(m, nullptr) << p.kind << " " << p.label << " " << p.coordinate;
        const double f = (*m)["frequency_hz"].get<double>(), d = (*m)["decay_rate_per_s"].get<double>();
        std::printf("  %-5s %-10s %-12s rotor3d %9.5f Hz %9.5f 1/s | peer %9.5f Hz %9.5f 1/s | df/f %+.2e dd %+.2e 1/s\n", p.kind, p.label,
                    p.coordinate, f, d, p.frequency_hz, p.decay_rate, f / p.frequency_hz - 1.0, d - p.decay_rate);
        EXPECT_NEAR(d, p.decay_rate, decay_tol) << p.label << " " << p.coordinate;
        EXPECT_NEAR(f / p.frequency_hz, 1.0, frequency_tol) << p.label << " " << p.coordinate;
    }
}

std::string caseText() {
    std::ifstream in(kData + "rotor_body_ff_gimbal.toml");
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

// The case with zero cyclic (the 1/rev flapping left in), written to dir/name.toml; without_body: no [body] section.
std::string untrimmedCase(const std::string& dir, const std::string& name, bool without_body) {
    std::string text = caseText();
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"cyclic_sin_deg = -2.63\n", "cyclic_sin_deg = 0.0\n"},
                                   {"cyclic_cos_deg = 0.39\n", "cyclic_cos_deg = 0.0\n"}})
        text.replace(text.find(from), from.size(), to);
    if (without_body) {  // the table headers at line starts (the header comment names them too)
        const auto from = text.find("\n[body]\n"), to = text.find("\n[stability]\n");
        EXPECT_TRUE(from != std::string::npos && to != std::string::npos && from < to);
        text.erase(from, to - from);
    }
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/" + name + ".toml";
    std::ofstream(path) << text;
    return path;
}

}  // namespace

// Peer at the rotor3d run's steady uniform inflow (lambda_i from summary inflow_state[0], checked below), produced by
//   /usr/bin/python3 scripts/rotor_body_floquet_reference.py --lag-stiffness 250 --lag-damping 1.0 --cd0 0.01 --collective-deg 6
//     --pivot-height 0.4 --roll-inertia 0.3 --pitch-inertia 0.5 --roll-frequency-hz 6 --pitch-frequency-hz 4
//     --body-damping-ratio 0.02 --steps 360 --equilibrium-steps 360  MU_ARGS
// with MU_ARGS = "--mu 0.2 --inflow 0.014514702958135442 --cyclic-cos-deg 0.39 --cyclic-sin-deg -2.63" (forward flight) or
// "--mu 0 --inflow 0.04108336538723475" (hover). Peer's own convergence: exponent change at the RK4 step halving
// (180 -> 360 steps/rev) 2.8e-6 1/s (mu 0.2) and 2.9e-6 1/s (hover); the shooting residual < 1e-11.
TEST(RotorBodyForwardFlight, HoverMultibladeAgreesWithRigidBladePeer) {
    std::string text = caseText();
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"advance_ratio = 0.2\n", "advance_ratio = 0.0\n"},
                                   {"cyclic_sin_deg = -2.63\n", "cyclic_sin_deg = 0.0\n"},
                                   {"cyclic_cos_deg = 0.39\n", "cyclic_cos_deg = 0.0\n"}})
        text.replace(text.find(from), from.size(), to);
    std::filesystem::create_directories("out_test_rotor_body_ff_hover");
    const std::string path = "out_test_rotor_body_ff_hover/hover.toml";
    std::ofstream(path) << text;
    const auto s = rotor3d::testing::runCommand("stability", path, "out_test_rotor_body_ff_hover");
    ASSERT_EQ(s["analysis"].get<std::string>(), "multiblade_eigen");
    // The stored peer numbers hold for this inflow and rotor inertia (peer: 0.757162 kg m^2 at its equilibrium).
    EXPECT_NEAR(s["inflow_state"][0].get<double>() / 0.04108336538723475, 1.0, 1e-4);
    EXPECT_NEAR(s["rotor_system"]["gimbal"]["rotor_tilt_inertia_kgm2"].get<double>() / 0.757162, 1.0, 1e-4);
    const std::vector<PeerMode> peer = {
        {"blade", "flap1", "regressing", 10.51957, -7.26895},  {"blade", "lag1", "regressing", 6.95094, -2.81843},
        {"body", "body_pitch", "", 5.31840, -1.61773},         {"blade", "lag1", "collective", 6.99862, -2.65036},
        {"body", "body_roll", "", 7.93884, -1.80214},          {"blade", "flap1", "collective", 10.65740, -8.93539},
        {"blade", "flap1", "progressing", 10.59296, -8.98538}, {"blade", "lag1", "progressing", 12.19322, -4.27620},
    };
    // Hover: both linearize about the same steady coning, so what differs is the blade's elasticity (first elastic
    // flap mode about 650 Hz against the 10 Hz rigid modes: (f / f_el)^2 ~ 2.4e-4 on frequencies) and small model
    // details (the 3D blade's stations and section fit, hex27 inertia). Observed: frequencies within 5e-5, decay rates
    // within 0.011 1/s (body roll, 0.6 %; the other modes within 0.004 1/s). Tolerances: 2.5e-4 (the elastic
    // estimate) and 0.02 1/s (about 1 % of the body decay rates, 0.25 % of the flap ones).
    compareWithPeer(s, peer, 0.02, 2.5e-4);
}

TEST(RotorBodyForwardFlight, ForwardFlightFloquetAgreesWithRigidBladePeer) {
    // Before the start-state fix in src/commands/stability_common.cpp (the march started from the centrifugal state at
    // the collective, not at the azimuth-0 pitch theta_0 + theta_1c) this case's march failed in its first steps.
    const auto s = rotor3d::testing::runCommand("stability", kData + "rotor_body_ff_gimbal.toml", "out_test_rotor_body_ff");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    EXPECT_NEAR(s["advance_ratio"].get<double>(), 0.2, 1e-12);
    EXPECT_NEAR(s["inflow_state"][0].get<double>() / 0.014514702958135442, 1.0, 1e-4);
    EXPECT_NEAR(s["rotor_system"]["gimbal"]["rotor_tilt_inertia_kgm2"].get<double>() / 0.761651, 1.0, 1e-4);
    // Peer's equilibrium: beta_0 1.262, beta_1c -0.050, beta_1s 0.010, zeta_0 0.120 deg (the cyclic nulls the 1/rev flap).
    const std::vector<PeerMode> peer = {
        {"blade", "flap1", "regressing", 10.49770, -7.06534},  {"blade", "lag1", "regressing", 6.95430, -2.75970},
        {"body", "body_pitch", "", 5.39545, -1.82961},         {"blade", "lag1", "collective", 6.99886, -2.62136},
        {"body", "body_roll", "", 8.01970, -1.89933},          {"blade", "flap1", "collective", 10.65285, -8.94152},
        {"blade", "flap1", "progressing", 10.57952, -9.02996}, {"blade", "lag1", "progressing", 12.20025, -4.21667},
    };
    // Both linearize about the periodic state at every azimuth (rotor3d: the structure in its rotating basis
    // transported to each azimuth's state, solver/periodic_structure; before, the structural matrices were taken
    // about the azimuth-0 state only and this comparison differed by up to 1.2e-3 in frequency, body pitch, and
    // 0.015 1/s). Observed: frequencies within 4.5e-5, decay rates within 0.0082 1/s (body roll; hover shows 0.011).
    // Tolerances: the hover ones (2.5e-4 from the blade's elasticity, 0.02 1/s).
    compareWithPeer(s, peer, 0.02, 2.5e-4);
}

// Zero cyclic: 2.9 deg of 1/rev flapping (peer: beta_0 1.422, beta_1c -2.709, beta_1s 1.032, zeta_0 0.094 deg), the case that
// needs the per-azimuth structure. Peer at the rotor3d run's inflow and body springs (checked below):
//   /usr/bin/python3 scripts/rotor_body_floquet_reference.py --lag-stiffness 250 --lag-damping 1.0 --cd0 0.01 --collective-deg 6
//     --pivot-height 0.4 --roll-inertia 0.3 --pitch-inertia 0.5 --body-stiffness 1460.6245337451617 775.4973957762378
//     --body-damping 1.5497707636455826 1.2342424389268016 --steps 360 --equilibrium-steps 360 --mu 0.2 --inflow 0.016721402254342516
// (the springs are rotor3d's, from its 4 Hz / 6 Hz with the rotor tilt inertia 0.727724 kg m^2 at its azimuth-0 state; the peer's
// own 0.727969 would move the body frequencies by 1e-4). Peer's RK4 step halving: 2.7e-6 1/s.
TEST(RotorBodyForwardFlight, UntrimmedFlappingFloquetAgreesWithRigidBladePeer) {
    const std::string path = untrimmedCase("out_test_rotor_body_ff_untrimmed", "untrimmed", false);
    const auto s = rotor3d::testing::runCommand("stability", path, "out_test_rotor_body_ff_untrimmed");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    EXPECT_NEAR(s["inflow_state"][0].get<double>() / 0.016721402254342516, 1.0, 1e-4);
    const auto& g = s["rotor_system"]["gimbal"];
    EXPECT_NEAR(g["stiffness_nm_per_rad"][0].get<double>() / 1460.6245337451617, 1.0, 1e-6);
    EXPECT_NEAR(g["stiffness_nm_per_rad"][1].get<double>() / 775.4973957762378, 1.0, 1e-6);
    EXPECT_NEAR(g["damping_nms_per_rad"][0].get<double>() / 1.5497707636455826, 1.0, 1e-6);
    EXPECT_NEAR(g["damping_nms_per_rad"][1].get<double>() / 1.2342424389268016, 1.0, 1e-6);
    const std::vector<PeerMode> peer = {
        {"blade", "flap1", "regressing", 10.49213, -6.96221},  {"blade", "lag1", "regressing", 6.94997, -2.76121},
        {"body", "body_pitch", "", 5.34402, -1.90502},         {"blade", "lag1", "collective", 6.98827, -2.62618},
        {"body", "body_roll", "", 7.93828, -1.90250},          {"blade", "flap1", "collective", 10.66810, -8.92253},
        {"blade", "flap1", "progressing", 10.57587, -9.01030}, {"blade", "lag1", "progressing", 12.17421, -4.20947},
    };
    // Observed: frequencies within 6.0e-5 (lag collective), decay rates within 0.0062 1/s (body roll). The structure frozen at
    // azimuth 0 (the code before solver/periodic_structure) missed by 2.6e-2 in frequency (body pitch +2.6 %, flap
    // progressing -2.5 %) and 0.14 1/s in decay rate (flap progressing -0.142, body roll +0.133, regressing lag +0.106):
    // 100x and 7x these tolerances. Tolerances: the hover ones (2.5e-4, 0.02 1/s).
    compareWithPeer(s, peer, 0.02, 2.5e-4);
}

// The same untrimmed rotor shaft-fixed (no [body]): the isolated-blade Floquet path (solver/aeroelastic_linearization,
// N blades over 1/N rev, the exponents once per multiblade coordinate) against the peer with the body left out:
//   /usr/bin/python3 scripts/rotor_body_floquet_reference.py --lag-stiffness 250 --lag-damping 1.0 --cd0 0.01 --collective-deg 6
//     --no-body --steps 360 --equilibrium-steps 360 --mu 0.2 --inflow 0.016721402254342516
// (the peer's uncoupled blades give every multiblade coordinate the same rotating exponent; step halving 8.6e-7 1/s).
TEST(RotorBodyForwardFlight, UntrimmedIsolatedBladesAgreeWithRigidBladePeer) {
    const std::string path = untrimmedCase("out_test_rotor_body_ff_untrimmed_fixed", "untrimmed_fixed", true);
    const auto s = rotor3d::testing::runCommand("stability", path, "out_test_rotor_body_ff_untrimmed_fixed");
    ASSERT_EQ(s["analysis"].get<std::string>(), "floquet");
    // The thrust of the run above, hence its uniform inflow (momentum theory), which the peer uses.
    EXPECT_NEAR(s["thrust_n"].get<double>() / 101.97436, 1.0, 1e-5);
    ASSERT_EQ(s["modes"].size(), 2u);
    const struct {
        const char* label;
        double frequency_hz, decay_rate;
    } peer[] = {{"lag1", 6.99506, -2.62431}, {"flap1", 10.65523, -8.94630}};
    for (const auto& p : peer) {
        const nlohmann::json* m = nullptr;
        for (const auto& mode : s["modes"])
            if (mode["label"] == p.label) m = &mode;
        ASSERT_NE(m, nullptr) << p.label;
        const double f = (*m)["frequency_hz"].get<double>(), d = (*m)["decay_rate_per_s"].get<double>();
        std::printf("  %-6s rotor3d %9.5f Hz %9.5f 1/s | peer %9.5f Hz %9.5f 1/s | df/f %+.2e dd %+.2e 1/s\n", p.label, f, d, p.frequency_hz,
                    p.decay_rate, f / p.frequency_hz - 1.0, d - p.decay_rate);
        EXPECT_EQ((*m)["multiblade_copies"].get<int>(), 3) << p.label;
        // Observed: frequencies within 3.6e-5 (lag), decay rates within 0.0007 1/s. The structure frozen at azimuth 0 missed by
        // 5.4e-3 (lag frequency) and 0.058 1/s (flap decay): 20x and 3x these tolerances. Tolerances: the hover ones.
        EXPECT_NEAR(f / p.frequency_hz, 1.0, 2.5e-4) << p.label;
        EXPECT_NEAR(d, p.decay_rate, 0.02) << p.label;
    }
}
