#pragma once
// Free-vortex wake of one or more rotors (issue 5 items 4 and 6), independent of the blade model.
//
// Model. Each blade trails one tip vortex from the last bound-vortex edge (optionally also a root
// vortex of opposite sign from the first edge) with strength = tip_vortex_fraction x the maximum
// bound circulation outboard of release_radius_ratio R at the azimuth it was released (Datta et al.,
// seed 002: 80 % outboard of 0.5 R). The vortex is a chain of straight segments between Lagrangian
// markers spaced one azimuth step in wake age; Vatistas n = 2 core, radius growing with age by seed 002
// eq. 2 (biot_savart.hpp CoreGrowth). The markers move with the freestream plus the velocity induced
// by every wake and every blade's bound vortex (Biot-Savart, biot_savart.hpp, single precision, OpenMP).
// The first `turns` of wake are free; `far_wake_turns` more are convected with the freestream plus the
// axial induced velocity each marker had when it left the free part (a frozen far wake: keeps the end of
// a truncated free wake from rolling up, and supplies most of the missing far-wake inflow). Optionally
// an inboard trailed sheet lumped into `inboard_trailers` filaments per blade (FreeWakeSettings).
//
// Governing equation and discretization: dr/dpsi + dr/dzeta = V(r)/Omega (Leishman 2006, Principles of
// Helicopter Aerodynamics, ch. 10; Bagai & Leishman 1995, J. Aircraft 32(6)), psi the blade azimuth,
// zeta the wake age, here with Delta psi = Delta zeta so that one step follows a marker along its
// characteristic.
//   - relaxation (periodic wake): Bagai & Leishman's five-point central difference about the cell
//     centre, which for equal steps is r(psi_k, zeta_m+1) = r(psi_k-1, zeta_m) + Delta t/4 [V(k-1, m) +
//     V(k, m) + V(k-1, m+1) + V(k, m+1)]; the whole periodic geometry is integrated along the
//     characteristics with the velocities of the previous iterate and under-relaxed, r <- r + w (r_new
//     - r); with predictor_corrector the velocities are recomputed on the predicted geometry and
//     averaged with the old ones (the predictor-corrector idea of their PIPC scheme).
//   - time marching: one step per azimuth step from the current wake, a Heun predictor-corrector
//     (Euler predictor, trapezoidal corrector), new markers released at the blade tips.
//   - symmetry: a single hovering rotor's wake is computed at blade 0's markers of step 0 and rotated
//     (N_b-fold and azimuthal symmetry); any set of rotors whose blades carry blade 0's circulation
//     shifted by 1/N_b revolution at blade 0's markers of every step (blade periodicity).
// KNOWN ISSUES (session 5, diagnosis in docs/verification.md "Free wake"):
//   - fixed: the hover relaxation diverged because the blade-to-blade (pairing) modes grew from the
//     float noise; with the N_b-fold symmetry it converges (6.1e-1 -> 1.5e-7 R in 60 iterations), and
//     the frozen far wake no longer carries the inertial radial velocity (markers went through the axis).
//   - open: the CONVERGED hover wake of this tip-vortex model has the young tip vortex rising to
//     z = +0.04 R at 90 deg of age (Landgrebe: -0.026 R) and passing over the following blade; the same
//     with time marching, and at Landgrebe's geometry the model's induced velocity at the young vortex is
//     +0.1..+0.7 m/s (10-50 deg) instead of Landgrebe's -3.4 m/s: the older turns just inboard induce upwash,
//     signs and self-induction are verified (tests/verification/test_free_wake_signs.cpp); an inboard
//     sheet (inboard_trailers) does not cure it with a fixed circulation (z(90 deg) still +0.03 R), and
//     coupled it only looked like Landgrebe with a sawtooth tip loading (kappa 0.5). Coupled hover results
//     (tests/long/test_free_wake_hover.cpp) are therefore wrong; coaxial hover does not converge
//     (lower rotor's young vortex rises 0.07 R towards the upper rotor); the forward-flight relaxation
//     residual stalls at ~3e-2 R although its inflow agrees with the converging time marching (0.1 %).
//
// Axes: one common frame for all rotors, the hub axes of CONTRACT.md: x downstream (azimuth 0),
// z up along the (parallel) shafts, y = z x x. Azimuth psi increases in each rotor's direction of
// rotation: blade radial unit (cos psi, sin psi, 0) counter-clockwise, (cos psi, -sin psi, 0) clockwise
// (seen from above). Freestream = velocity of the air relative to the hubs. Inflow ratios positive down.
//
// Use from a blade model (rigid lifting line here, the 3D aeroelastic solver later), once per revolution:
//     FreeWake wake(rotors, flight, settings);
//     wake.setCirculation(history);          // Gamma[rotor][blade].circulation[step][panel] of the revolution
//     wake.initializeGeometry();             // first time only: momentum-theory helix
//     wake.iterate();  (or relax(), or marchRevolution())
//     auto inflow = wake.bladeInflow();      // induced velocity at every panel midpoint, every step
// then compute the new airloads and Gamma and repeat. See solveRigidFreeWake for the complete loop.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "rotor3d/aero/biot_savart.hpp"
#include "rotor3d/aero/inflow.hpp"
#include "rotor3d/aero/rigid_blade_rotor.hpp"

namespace rotor3d::aero {

struct FreeWakeRotor {
    Eigen::Vector3d hub_position = Eigen::Vector3d::Zero();  // m, common frame
    bool clockwise = false;      // seen from above
    int blade_count = 2;
    double radius = 0;           // R [m]
    double rotational_speed = 0; // Omega [rad/s] > 0 (equal for all rotors: one azimuth grid)
    double phase = 0;            // azimuth of blade 0 at step 0 [rad]; blade b adds 2 pi b / N_b
    // Radii of the bound-vortex panel edges, root to tip [m] (N + 1, increasing); the tip vortex is
    // released at the last edge, the root vortex at the first.
    std::vector<double> panel_edges;
    double tip_chord = 0;        // the vortex's chord c [m] of r_c0 = ratio c and the Reynolds number (see core_chord)
};

struct FreeWakeFlight {
    Eigen::Vector3d freestream = Eigen::Vector3d::Zero();  // air relative to the hubs [m/s], common frame
    double density = 1.225;               // [kg/m^3]
    double dynamic_viscosity = 1.81e-5;   // [Pa s] (air at 15 C; CO2 at Mars chamber ~1.1e-5)
};

// Freestream of a forward flight: in-plane mu Omega R downstream, through the disk (mu tan(shaft
// tilt, forward positive) + climb ratio) Omega R downward.
Eigen::Vector3d freestreamVelocity(double tip_speed, double advance_ratio, double shaft_tilt_rad,
                                   double climb_ratio = 0);

enum class WakeSolution { relaxation, time_marching };

struct FreeWakeSettings {
    WakeSolution solution = WakeSolution::relaxation;
    double azimuth_step_deg = 5;     // also the wake-age step; 360 / step must be an integer
    double turns = 6;                // free wake turns
    double far_wake_turns = 2;       // frozen-velocity turns after the free ones (0: none)
    double tip_vortex_fraction = 0.8;
    double release_radius_ratio = 0.5;     // Gamma_max is taken outboard of this r/R
    bool root_vortex = false;              // root vortex of -Gamma_tip from the first edge
    // Inboard trailed vortex sheet, lumped into this many free filaments per blade (0: none): radial
    // bands of equal width from the root to the tip, each filament released at the panel edge nearest
    // its band's middle with the trailed circulation sum (Gamma_e-1 - Gamma_e) of the band's edges
    // inboard of the Gamma_max panel (the outboard part rolls up into the tip vortex). Kept for
    // sheet_turns of wake age, then dropped. Excludes root_vortex (the first band holds the root edge).
    int inboard_trailers = 0;
    double sheet_turns = 1;
    double initial_core_radius_over_chord = 0.1;  // r_c0 / c
    // Which chord the callers building FreeWakeRotor::tip_chord take as c: "mean" (blade area / span of the lifting
    // line; seed 002 writes eq. 2 with "the chord" and gives a mean chord c_bar) or "tip" (the chord at the tip). Equal
    // for a rectangular blade; for the pointed Mars blade (tip chord 7.4 mm, mean about 75 mm) the tip chord gives a
    // 0.7 mm core.
    std::string core_chord = "mean";
    bool core_growth = true;               // seed 002 eq. 2; off: r_c = r_c0 at every age
    double lamb_oseen_constant = 1.25643;  // a
    double turbulent_viscosity_ratio = 16; // delta
    double relaxation = 0.5;               // under-relaxation factor w in (0, 1]
    bool predictor_corrector = false;      // two velocity evaluations per relaxation iteration
    double tolerance = 1e-4;               // RMS marker change per iteration / R (relax())
    int max_iterations = 200;
    // Hover (single rotor, axial freestream, rigid blades, circulation the same on every blade and
    // every azimuth): the wake is axisymmetric, velocities are computed at one azimuth and rotated.
    bool use_symmetry = true;

    void validate() const;  // InputError naming the key
};

// Bound circulation of one blade over one revolution and (optional) its quarter-chord line.
struct BladeCirculationHistory {
    std::vector<std::vector<double>> circulation;  // [step][panel] [m^2/s], positive lifting
    // Optional [step][edge] quarter-chord edge positions relative to the hub [m, common axes]
    // (elastic blade); empty: straight radial line at panel_edges in the hub plane.
    std::vector<std::vector<Eigen::Vector3d>> quarter_chord_edges;
};
using RotorCirculationHistory = std::vector<BladeCirculationHistory>;  // one per blade

// Induced velocity at the panel midpoints of one blade's quarter-chord line, every azimuth step.
struct BladeInflowHistory {
    std::vector<std::vector<Eigen::Vector3d>> induced_velocity;  // [step][panel] [m/s], common axes
    std::vector<std::vector<double>> inflow_ratio;               // [step][panel] -v_z / (Omega R)
};

struct FreeWakeReport {
    int iterations = 0;       // relaxation iterations or revolutions
    double change = 0;        // last RMS marker change / R
    bool converged = false;
    int velocity_evaluations = 0;  // whole-wake Biot-Savart evaluations
    double interactions = 0;       // segment-point interactions
};

class FreeWake {
public:
    FreeWake(std::vector<FreeWakeRotor> rotors, FreeWakeFlight flight, FreeWakeSettings settings);

    int azimuthSteps() const { return steps_; }
    double azimuthStep() const { return step_; }          // [rad]
    int markerCount() const { return markers_; }          // per vortex line, age 0 .. markers - 1
    int freeMarkerCount() const { return free_markers_; } // ages 0 .. free - 1 are free
    int lineCount() const { return static_cast<int>(lines_.size()); }
    const std::vector<FreeWakeRotor>& rotors() const { return rotors_; }
    const FreeWakeSettings& settings() const { return settings_; }
    const FreeWakeFlight& flight() const { return flight_; }
    double bladeAzimuth(int rotor, int blade, int step) const;  // [rad]
    bool hasCirculation() const { return !circulation_.empty(); }
    const std::vector<RotorCirculationHistory>& circulation() const { return circulation_; }

    // Validates the sizes (rotors, blades, steps, panels) and refreshes the segment strengths.
    void setCirculation(std::vector<RotorCirculationHistory> circulation);
    // Momentum-theory helix: markers convected by freestream + uniform Glauert inflow of each rotor's
    // thrust (Kutta-Joukowski from the circulation), no contraction. Needs setCirculation first.
    void initializeGeometry();
    // Relaxation mode: one iteration; returns the RMS marker change / R.
    double iterate();
    // Relaxation to settings.tolerance or max_iterations.
    FreeWakeReport relax();
    // Time marching: one revolution of azimuth steps with the circulation history; the geometry of
    // each step is kept for the queries. Returns the RMS change / R against the previous revolution.
    double marchRevolution();

    // Induced velocity (wakes and bound vortices, no freestream) at arbitrary points, with the wake
    // of azimuth step `step`.
    void inducedVelocities(int step, const PointSet<double>& points, VelocitySet<double>& velocities) const;
    Eigen::Vector3d inducedVelocity(int step, const Eigen::Vector3d& point) const;
    // [rotor][blade]: at the panel midpoints of the quarter-chord line.
    std::vector<std::vector<BladeInflowHistory>> bladeInflow() const;

    // Marker position [m] of a vortex line (line = its index in lineCount(); tip lines come first:
    // tipLine(rotor, blade)), at azimuth step `step` and age index `age`.
    int tipLine(int rotor, int blade) const;
    const Eigen::Vector3d& marker(int line, int step, int age) const;
    double segmentCirculation(int line, int step, int age) const;  // of segment age -> age + 1
    double coreRadius(int rotor, int age) const;                   // of segment age -> age + 1
    double tipVortexStrength(int rotor, int blade, int step) const;
    // Thrust of each rotor from Kutta-Joukowski on the bound vortices in the rotational velocity
    // (rho Omega r Gamma dr, blade- and azimuth-averaged) [N].
    double kuttaJoukowskiThrust(int rotor) const;
    bool symmetric() const { return symmetric_; }
    bool bladePeriodic() const { return blade_periodic_; }
    const FreeWakeReport& statistics() const { return statistics_; }

    // The tip vortices of one step as VTK XML PolyData polylines (ParaView), point data: wake age
    // [deg], circulation [m^2/s], core radius [m]; the blades' quarter-chord lines as more polylines.
    void writeVtp(const std::filesystem::path& path, int step = 0) const;

private:
    enum class LineKind { tip, root, sheet };
    struct Line {
        int rotor = 0, blade = 0, edge = 0;
        double sign = 1;
        LineKind kind = LineKind::tip;
        double band_inner = 0, band_outer = 0;  // sheet: radial band of the lumped edges [m]
        int markers = 0, free_markers = 0;      // this line's markers (sheets are shorter)
    };
    using Slice = std::vector<Eigen::Vector3d>;  // lines x markers, index line * markers + age

    Eigen::Vector3d bladeEdge(int rotor, int blade, int step, int edge) const;
    int strongestPanel(int rotor, int blade, int step) const;  // of max |Gamma| outboard of the release radius
    double lineStrength(const Line& line, int step) const;       // trailed at `step`, with the line's sign
    double rotationSense(int rotor) const { return rotors_[rotor].clockwise ? -1.0 : 1.0; }
    void refreshSegmentCirculation();
    void buildSegments(int step, const Slice& geometry, const std::vector<double>& circulation,
                       VortexSegments<float>& segments) const;
    // first_blade_only: markers of blade 0's lines only (hover symmetry), the others get the freestream.
    void velocitiesAt(int step, const Slice& geometry, const std::vector<double>& circulation, Slice& velocity,
                      bool first_blade_only = false) const;
    void allVelocities(const std::vector<Slice>& geometry, std::vector<Slice>& velocity) const;
    void integrateCharacteristics(const std::vector<Slice>& velocity, std::vector<Slice>& result) const;
    void fillFarWake(std::vector<Slice>& velocity) const;
    double rmsChange(const std::vector<Slice>& a, const std::vector<Slice>& b) const;
    bool detectSymmetry() const;
    bool detectBladePeriodicity() const;  // blade b = blade 0 shifted by b/N_b revolution, every rotor

    std::vector<FreeWakeRotor> rotors_;
    FreeWakeFlight flight_;
    FreeWakeSettings settings_;
    int steps_ = 0, markers_ = 0, free_markers_ = 0;
    double step_ = 0, time_step_ = 0, reference_radius_ = 1;
    std::vector<Line> lines_;
    std::vector<std::vector<double>> core_radius_;  // [rotor][age]
    std::vector<RotorCirculationHistory> circulation_;
    std::vector<Slice> geometry_;                     // [step]
    std::vector<std::vector<double>> segment_circulation_;  // [step][line * markers + age]
    std::vector<Slice> far_velocity_;                 // time marching: frozen far-wake velocities
    bool symmetric_ = false;
    bool blade_periodic_ = false;  // relaxation evaluates blade 0's markers only (allVelocities)
    bool initialized_ = false;
    mutable FreeWakeReport statistics_;
};

// ---------------------------------------------------------------------------------------------
// Rigid-blade coupling: Gamma = c U cl / 2 from the section polar with the free-wake inflow.

struct FreeWakeBlade {
    std::vector<double> chord;  // per panel [m] (panels between FreeWakeRotor::panel_edges)
    std::vector<double> twist;  // per panel [rad], added to the pitch
    SectionPolar polar;         // cl, cd(alpha, Mach, radius)
};

struct RigidFreeWakeOptions {
    double speed_of_sound = 340.3;
    double circulation_relaxation = 0.5;  // Gamma <- Gamma + w (Gamma_section - Gamma)
    double tolerance = 1e-4;              // on the wake change (/R) and the Gamma change (/ Gamma max)
    int max_iterations = 300;
    int min_iterations = 5;
};

struct FreeWakeRotorPerformance {
    double thrust = 0, torque = 0, power = 0, induced_power = 0;  // [N], [N m], [W], [W]
    double thrust_coefficient = 0, power_coefficient = 0, induced_power_coefficient = 0;
    double solidity = 0, blade_loading = 0;  // sigma, C_T / sigma
    double figure_of_merit = 0;              // C_T^(3/2) / (sqrt 2 C_P), eq. 3 of seed 002
    double induced_power_factor = 0;         // kappa = C_Pi / (C_T^(3/2) / sqrt 2)
    double mean_inflow_ratio = 0;            // area-weighted (r dr) mean lambda_i over the disk
    std::vector<double> radius;              // panel midpoints [m]
    std::vector<double> mean_circulation, mean_inflow, mean_thrust_per_span;  // azimuth means per panel
};

struct RigidFreeWakeResult {
    std::vector<FreeWakeRotorPerformance> rotors;
    int iterations = 0;
    double wake_change = 0, circulation_change = 0;
    bool converged = false;
};

// Iterates Gamma -> wake -> inflow -> section loads -> Gamma to convergence (one wake iteration,
// relaxation or one time-marched revolution, per circulation update). `wake` keeps its geometry, so
// a sweep warm-starts from the previous point; without circulation it starts from uniform momentum
// inflow. blades and controls: one per rotor. Loads: thrust dL cos phi - dD sin phi, torque r (dL sin
// phi + dD cos phi), induced power Omega r dL sin phi, phi = atan(U_P / U_T) (no radial flow).
RigidFreeWakeResult solveRigidFreeWake(FreeWake& wake, const std::vector<FreeWakeBlade>& blades,
                                       const std::vector<PitchControls>& controls,
                                       const RigidFreeWakeOptions& options = {});

// Landgrebe's (1972) generalized hover tip-vortex geometry (Leishman 2006 ch. 10):
//   r/R = A + (1 - A) exp(-Lambda zeta), A = 0.78, Lambda = 0.145 + 27 C_T;
//   z/R = k1 zeta (zeta <= 2 pi / N_b), k1 2 pi / N_b + k2 (zeta - 2 pi / N_b) after,
//   k1 = -0.25 (C_T / sigma + 0.001 theta_tw), k2 = -(1.41 + 0.0141 theta_tw) sqrt(C_T / 2), theta_tw in deg.
struct LandgrebeWake {
    double thrust_coefficient = 0, solidity = 0, twist_deg = 0;
    int blade_count = 2;
    double radius(double wake_age) const;  // r/R
    double axial(double wake_age) const;   // z/R (negative: below the rotor)
};

}  // namespace rotor3d::aero
