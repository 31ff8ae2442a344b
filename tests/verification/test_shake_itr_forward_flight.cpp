// Shake-and-decay against Floquet on an ELASTIC blade in forward flight with 1/rev flapping and cyclic pitch:
// the seed-000 ITR bearingless blade as an equivalent solid (examples/bearingless_itr/bearingless_rotating.toml,
// 817 rpm, 4 blades, precone 4 deg, uniform inflow) at mu = 0.23, shaft 4 deg forward, theta_75 = 4 deg,
// theta_1c = 1 deg, theta_1s = -3 deg. The independent answer is the same nonlinear model's time response:
// `rotor3d transient` with [shake] excites the regressing lag by cyclic pitch, cuts off and fits the decay of
// the tip lag (minus the periodic response); `rotor3d stability` gives the Floquet exponent of the blades
// linearized about the marched periodic response. Checks the per-azimuth structural linearization
// (solver/periodic_structure) where the blade bends and pitches over the revolution (no rigid-blade peer).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.hpp"

namespace {

std::string itrForwardFlightCase() {
    std::ifstream in(std::string(ROTOR3D_SOURCE_DIR) + "/examples/bearingless_itr/bearingless_rotating.toml");
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"\ninflow = \"uniform\"\n", "\ninflow = \"uniform\"\nadvance_ratio = 0.23\nshaft_tilt_deg = 4.0\n"},
          {"\ncollective_deg = 0.0\n", "\ncollective_deg = 4.0\ncyclic_cos_deg = 1.0\ncyclic_sin_deg = -3.0\n"}}) {
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    text += "\n[shake]\nexcitation = \"cyclic_cos\"\ntarget = \"regressing_lag\"\namplitude_deg = 0.5\ncycles = 3\nstart_revolutions = 4\n"
            "decay_revolutions = 14\nskip_revolutions = 0.5\nsignal = \"tip_lag\"\n";
    return text;
}

}  // namespace

TEST(ShakeDecay, ElasticBladeForwardFlightMatchesPerAzimuthFloquet) {
    const std::string dir = "out_test_shake_itr_ff";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/itr_ff.toml";
    std::ofstream(path) << itrForwardFlightCase();
    const auto fl = rotor3d::testing::runCommand("stability", path, dir + "/stability");
    ASSERT_EQ(fl["analysis"], "floquet");
    double sigma_fl = 0.0, f_fl = 0.0;
    for (const auto& m : fl["modes"])
        if (m["label"] == "lag1") {
            sigma_fl = m["decay_rate_per_s"].get<double>();
            f_fl = m["frequency_hz"].get<double>();
        }
    ASSERT_LT(sigma_fl, 0.0);
    const auto sh = rotor3d::testing::runCommand("transient", path, dir + "/shake");
    ASSERT_EQ(sh["identified_modes"].size(), 2u);
    for (const auto& m : sh["identified_modes"]) {
        const double sigma = m["decay_rate_per_s"].get<double>(), f = m["frequency_hz"].get<double>();
        std::printf("  %-20s shake %.4f Hz %.4f 1/s | Floquet %.4f Hz %.4f 1/s | %+.2f %% decay, %+.2f %% frequency\n",
                    m["method"].get<std::string>().c_str(), f, sigma, f_fl, sigma_fl, 100 * (sigma_fl / sigma - 1), 100 * (f_fl / f - 1));
        // Observed: shake -0.3229 (matrix pencil) / -0.3183 1/s (moving block), 8.098 Hz; Floquet -0.3133 1/s (-3.0 / -1.6 %),
        // 8.147 Hz (+0.6 %); with 30 decay revolutions instead of 14 the shake gives -0.3216 / -0.3211 1/s (Floquet -2.6 %).
        // With the structure frozen at azimuth 0 the Floquet lag decay was -0.4384 1/s (+36 %). Tolerances: 5 % on the decay
        // rate (1.7x the observed; the shake's method spread is 1.4 % in this 1 s record with the periodic images f -+ 1/rev),
        // 1.5 % on the frequency (the 0.6 % offset is also there with the old linearization: not from the structure's
        // azimuth variation, not explained).
        EXPECT_NEAR(sigma_fl / sigma, 1.0, 0.05) << m["method"];
        EXPECT_NEAR(f_fl / f, 1.0, 0.015) << m["method"];
    }
}
