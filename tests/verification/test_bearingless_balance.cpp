// The mass-balanced blade of the two-path ITR rotor (seed 000; scripts/bearingless_balance.py): the generated
// cases' mesh + [[point_mass]] entries, lumped on the nearest nodes by rotor3d, must give every blade node plane
// the unbalanced box's mass, Table 4's radius of gyration k_m about its CG and its CG at the quarter chord
// (the box alone: mid-chord). Measured from the nodal mass matrix (row sums: exact first moments, and exact second
// moments on the rectangular 27-node sections, Simpson's rule).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "labelled_frequencies.hpp"
#include "rotor3d/io/case_file.hpp"
#include "rotor3d/io/model.hpp"

using namespace rotor3d;

namespace {
const std::string kDir = std::string(ROTOR3D_SOURCE_DIR) + "/examples/bearingless_itr/";

std::string table2Note(double f, double measured) {
    char text[64];
    std::snprintf(text, sizeof text, ", Table 2 %.2f Hz (%+.1f %%)", measured, 100.0 * (f / measured - 1.0));
    return text;
}

struct Plane {
    double mass = 0, cg_from_le = 0, chord = 0;
    double k_m = 0;       // polar radius of gyration about the plane's CG
    double k_m_axis = 0;  // about the pitch axis (the section centre)
};

// Per blade node plane (mesh.node_station; the clevis/blade junction plane left out: it carries clevis mass).
std::map<int, Plane> bladePlanes(const std::string& file) {
    const Model model = buildModel(readCaseFile(file));
    const auto system = makeStructuralSystem(model);
    const Eigen::SparseMatrix<double> M = system->nodalMassMatrix();
    const Mesh& mesh = model.mesh;
    Eigen::VectorXd lumped = Eigen::VectorXd::Zero(M.rows());
    for (int k = 0; k < M.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(M, k); it; ++it) lumped[it.row()] += it.value();
    const int blade = 3, clevis = 2;
    EXPECT_EQ(mesh.region_names.at(blade), "blade");
    EXPECT_EQ(mesh.region_names.at(clevis), "clevis");
    std::set<int> blade_stations, clevis_stations;
    for (std::size_t e = 0; e < mesh.elements.size(); ++e)
        for (int n : mesh.elements[e]) {
            if (mesh.element_region[e] == blade) blade_stations.insert(mesh.node_station.at(n));
            if (mesh.element_region[e] == clevis) clevis_stations.insert(mesh.node_station.at(n));
        }
    std::map<int, std::vector<int>> nodes;
    for (std::size_t n = 0; n < mesh.node_station.size(); ++n)
        if (blade_stations.count(mesh.node_station[n]) && !clevis_stations.count(mesh.node_station[n]))
            nodes[mesh.node_station[n]].push_back(static_cast<int>(n));
    std::map<int, Plane> planes;
    for (const auto& [station, list] : nodes) {
        // Geometry from the nodes: centre (on the pitch axis), chord direction (largest extent, toward +Y = the
        // leading edge) and span direction (the plane's normal).
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int n : list) centre += mesh.nodes[n];
        centre /= static_cast<double>(list.size());
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int n : list) cov += (mesh.nodes[n] - centre) * (mesh.nodes[n] - centre).transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
        Eigen::Vector3d chord_dir = es.eigenvectors().col(2), span_dir = es.eigenvectors().col(0);
        if (chord_dir.y() < 0) chord_dir = -chord_dir;
        Plane p;
        double smin = 1e300, smax = -1e300, first = 0, second = 0;
        Eigen::Vector3d moment = Eigen::Vector3d::Zero();
        for (int n : list) {
            const Eigen::Vector3d d = mesh.nodes[n] - centre;
            const double s = d.dot(chord_dir);
            smin = std::min(smin, s);
            smax = std::max(smax, s);
            p.mass += lumped[n];
            first += lumped[n] * s;
            moment += lumped[n] * d;
        }
        const Eigen::Vector3d cg = moment / p.mass;
        for (int n : list) {
            const Eigen::Vector3d d = mesh.nodes[n] - centre, r = d - cg;
            second += lumped[n] * (r - r.dot(span_dir) * span_dir).squaredNorm();
            p.k_m_axis += lumped[n] * (d - d.dot(span_dir) * span_dir).squaredNorm();
        }
        p.k_m_axis = std::sqrt(p.k_m_axis / p.mass);
        p.chord = smax - smin;
        p.cg_from_le = (smax - first / p.mass) / p.chord;
        p.k_m = std::sqrt(second / p.mass);
        planes[station] = p;
    }
    return planes;
}

std::map<std::string, double> frequencies(const CaseFile& c, double rpm) { return rotor3d::testing::labelledFrequencies(c, rpm); }

void expectBalanced(const std::string& unbalanced_file, const std::string& balanced_file) {
    const auto plain = bladePlanes(kDir + unbalanced_file), balanced = bladePlanes(kDir + balanced_file);
    ASSERT_EQ(plain.size(), balanced.size());
    ASSERT_GE(plain.size(), 40u);  // 16 + 8 blade elements: 48 planes outboard of the junction
    // Table 4 radius of gyration k_m / R: blade element 2 (inboard, 0.5625 R) 0.02362, element 1 (outboard) 0.02236.
    const double R = 0.9144, km_inboard = 0.02362 * R, km_outboard = 0.02236 * R;
    double mass_plain = 0, mass_balanced = 0, worst_cg = 0, worst_km = 0;
    for (const auto& [station, p] : plain) {
        const Plane& b = balanced.at(station);
        mass_plain += p.mass;
        mass_balanced += b.mass;
        // Same mass per plane: the script puts back exactly what it took from the density (3-point Gauss, as the
        // mass matrix); a point mass lumped on a node of the wrong plane would move ~1/3 of a plane's mass.
        EXPECT_NEAR(b.mass / p.mass, 1.0, 1e-6) << "station " << station;
        // The box: CG at mid-chord (up to the rounding of the node coordinates).
        EXPECT_NEAR(p.cg_from_le, 0.5, 1e-6) << "station " << station;
        // Balanced: at the quarter chord (the lattice lines are at fixed chord fractions; 1e-4 = the rounding of
        // the generated positions and of the density to 6 digits).
        EXPECT_NEAR(b.cg_from_le, 0.25, 1e-4) << "station " << station;
        // The polar inertia about the CG is the box's (same k_m to 1e-4; the script's default --inertia-about=cg) ...
        EXPECT_NEAR(b.k_m / p.k_m, 1.0, 1e-4) << "station " << station;
        // ... and about the pitch axis it grows by (0.25 c)^2 per unit mass, the parallel-axis term ...
        EXPECT_NEAR(b.k_m_axis * b.k_m_axis, p.k_m * p.k_m + std::pow(0.25 * p.chord, 2), 1e-4 * p.k_m * p.k_m)
            << "station " << station;
        // ... and k_m is Table 4's (the equivalent sections are sized on it), except at the blade_2 / blade_1
        // interface plane, which has the mean section of the two elements: 3 %.
        const double km_table = p.chord > 0.071 ? km_inboard : km_outboard;
        const double km_tolerance = std::abs(p.chord - 0.0727252) < 1e-4 || std::abs(p.chord - 0.0689207) < 1e-4 ? 1e-3 : 0.03;
        EXPECT_NEAR(b.k_m / km_table, 1.0, km_tolerance) << "station " << station;
        worst_cg = std::max(worst_cg, std::abs(b.cg_from_le - 0.25));
        worst_km = std::max(worst_km, std::abs(b.k_m / p.k_m - 1.0));
    }
    std::printf("%s: %zu blade planes, mass %.6f kg (box %.6f kg), CG worst |x/c - 0.25| %.2e, k_m worst rel %.2e\n",
                balanced_file.c_str(), balanced.size(), mass_balanced, mass_plain, worst_cg, worst_km);
    EXPECT_NEAR(mass_balanced / mass_plain, 1.0, 1e-7);
}
}  // namespace

TEST(BearinglessBalance, StabilityCaseHasQuarterChordCgWithTheBoxMassAndInertia) {
    expectBalanced("stability_hover_two_path.toml", "stability_hover_two_path_balanced.toml");
}

TEST(BearinglessBalance, NonRotatingCaseHasQuarterChordCgWithTheBoxMassAndInertia) {
    expectBalanced("bearingless_two_path.toml", "bearingless_two_path_balanced.toml");
}

TEST(BearinglessBalance, FrequenciesStayAtTable2AndTheUnbalancedModel) {
    // The balance keeps mass, spanwise distribution, flap inertia and k_m about the section CG, so the modes must
    // stay where the unbalanced two-path model has them (test_bearingless_two_path: Table 2 with its tolerances).
    // What moves them: the CG 0.25 c ahead of the elastic axis (mid-chord) couples flap and torsion inertially.
    // Non-rotating the shifts are 0.03-1.4 % (flap3 the most): tolerance 2 %. At 817 rpm torsion1 (62 Hz) lies
    // between flap2 (39 Hz) and flap3 (78 Hz) and the coupled modes repel: flap2 -3.4 %, flap3 -2.3 %, torsion1
    // +2.9 % (docs/verification.md): tolerance 5 %. Keeping k_m about the pitch axis instead (bearingless_balance.py
    // --inertia-about=pitch-axis) moves the non-rotating torsion1 to 111 Hz (+84 %): the test tells the two apart.
    const CaseFile plain = readCaseFile(kDir + "bearingless_two_path.toml");
    const CaseFile balanced = readCaseFile(kDir + "bearingless_two_path_balanced.toml");
    const std::map<std::string, std::pair<double, double>> measured = {
        {"flap1", {3.13, 0.03}}, {"lag1", {7.90, 0.04}}, {"flap2", {18.52, 0.03}},
        {"flap3", {55.56, 0.12}}, {"torsion1", {60.05, 0.01}}, {"lag2", {73.94, 0.12}}};
    for (const double rpm : {0.0, 817.0}) {
        CaseFile p = plain, b = balanced;
        p.rotor.rpm = b.rotor.rpm = rpm;
        const auto fp = frequencies(p, rpm), fb = frequencies(b, rpm);
        for (const auto& [mode, m] : measured) {
            ASSERT_TRUE(fb.count(mode) && fp.count(mode)) << mode << " at " << rpm << " rpm";
            std::printf("%4.0f rpm %-9s unbalanced %8.3f Hz, balanced %8.3f Hz (%+.2f %%)%s\n", rpm, mode.c_str(),
                        fp.at(mode), fb.at(mode), 100.0 * (fb.at(mode) / fp.at(mode) - 1.0),
                        rpm == 0.0 ? table2Note(fb.at(mode), m.first).c_str() : "");
            EXPECT_NEAR(fb.at(mode) / fp.at(mode), 1.0, rpm == 0.0 ? 0.02 : 0.05) << mode << " at " << rpm << " rpm";
            // Table 2 is non-rotating; torsion1 (the pitch link was fitted to it on the unbalanced model): 1 %.
            if (rpm == 0.0) {
                EXPECT_NEAR(fb.at(mode) / m.first, 1.0, m.second) << mode;
            }
        }
    }
}

TEST(BearinglessBalance, GeneratedCasesAreTheScriptsOutput) {
    // The committed *_balanced.toml files are scripts/bearingless_balance.py's output (README's commands): not hand-edited.
    if (std::system("/usr/bin/python3 -c 'import numpy, tomllib' > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "/usr/bin/python3 with numpy and tomllib (3.11) not available";
    const std::string src = ROTOR3D_SOURCE_DIR;
    const std::filesystem::path out = std::filesystem::temp_directory_path() / "rotor3d_test_bearingless_balance.toml";
    auto slurp = [](const std::string& path) {
        std::ifstream in(path);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    for (const auto& [source, options] : {std::pair<std::string, std::string>{"bearingless_two_path", ""},
                                          {"stability_hover_two_path", " --static-load-steps=100"}}) {
        const std::string command = "cd '" + src + "' && /usr/bin/python3 scripts/bearingless_balance.py examples/bearingless_itr/" +
                                    source + ".toml" + options + " > '" + out.string() + "'";
        ASSERT_EQ(std::system(command.c_str()), 0) << command;
        EXPECT_EQ(slurp(out.string()), slurp(kDir + source + "_balanced.toml")) << source << ": rerun " << command;
    }
    std::filesystem::remove(out);
}
