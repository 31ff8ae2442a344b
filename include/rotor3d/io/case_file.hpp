#pragma once
// The case file (TOML, CONTRACT.md): strictly read, every key checked for name, type and range.
#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rotor3d/meshing/blade.hpp"
#include "rotor3d/meshing/mesh.hpp"
#include "rotor3d/solver/material.hpp"
#include "rotor3d/solver/pitch_link.hpp"
#include "rotor3d/solver/root_joint.hpp"

namespace rotor3d {

struct MeshSection {
    std::string kind = "box";
    BoxMeshSpec box;                             // kind = "box"; its axis1, axis2 also for kind = "file"
    std::string material;
    std::vector<std::string> segment_materials;  // [[mesh.segment]] material names
    std::vector<std::string> segment_tube_materials;  // [[mesh.segment]] tube_material names ("" = no tube)
    BladeSpec blade;  // kind = "blade"; "step" | "surface": stations and airfoils cut from `file`
    std::filesystem::path file;                  // kind = "step" | "surface" | "file", from the case folder
    std::shared_ptr<const Mesh> file_mesh;       // kind = "file": the Gmsh mesh as read
    std::vector<std::string> region_materials;   // kind = "file": material name per region of file_mesh
};

struct RootSection {
    std::string kind = "clamped";  // clamped | joint
    std::optional<Eigen::Vector3d> hinge;  // default: root face centre on the X axis
    std::array<int, 3> sequence{0, 1, 2};
    std::array<JointDof, 6> dofs{};  // tx ty tz flap lag pitch (angles in rad here)
    std::optional<PitchLinkSpec> pitch_link;  // [root.pitch_link]: needs torque tube segments
};

struct RotorSection {
    double rpm = 0.0;
    double hub_radius = 0.0;
    std::string direction = "ccw";
    double precone_deg = 0.0;
};

struct ModalSection {
    int modes = 8;
    double shift_hz = 0.0;
    bool coriolis = false;  // complex modes with Coriolis and joint damping
    bool about_steady_state = true;  // with rpm > 0: modes about the nonlinear steady rotating state
};

struct RigidBodySpec {  // attached to the blade side of the root joint
    double mass = 0.0;
    Eigen::Vector3d center_of_gravity = Eigen::Vector3d::Zero();
    Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // principal, about the CG, along X Y Z
};

struct PointMassSpec {  // lumped on the mesh node nearest to `position`
    double mass = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct MeasuredFrequency {
    double rpm, frequency_hz;
    std::string label;
};

struct FanplotSection {
    double rpm_start = 0.0, rpm_stop = 0.0, rpm_step = 0.0;  // stop = 0: from [rotor] rpm
    int per_rev_lines = 8;
    std::vector<MeasuredFrequency> measured;
};

struct StaticSection {
    Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();
    Eigen::Vector3d tip_moment = Eigen::Vector3d::Zero();
    bool nonlinear = true;
    int load_steps = 1;
    int max_iterations = 25;
    double tolerance = 1e-8;
};

struct StressSection {
    std::optional<double> temperature_c;  // selects allowables given as temperature tables
    std::vector<std::string> criteria;     // empty: all criteria the allowables support
    bool cauchy = false;                   // also Cauchy stress (default: second Piola-Kirchhoff)
    // Which saved results: "auto" (DIR/azimuth_states.* of a transient when present and newer than
    // DIR/state.bin, else the static state), "static" (state.bin, or solve), "azimuth_states" (required).
    std::string source = "auto";
    int vtu_every = 1;                     // VTU of every N-th azimuth (0: none)
};

struct ConvergenceSection {
    int levels = 3;                    // nested meshes: the case's own, then refined `levels - 1` times
    std::array<int, 3> refine{2, 1, 1};  // element count factor per level along X, Y, Z (blade: span, around, through)
    std::vector<std::string> analyses;   // "static", "modal" (default: what `quantities` needs, else all that apply)
    std::vector<std::string> quantities;  // names or groups (convergence.cpp); empty: all that apply
    std::optional<std::array<double, 2>> stress_span;  // m, X range of the *_span peak-stress quantities
    std::string stress_points = "nodes";  // nodes (element-extrapolated, averaged per part) | gauss
    bool stress_by_part = false;          // also each part's peak stress
    std::string stress_span_location;     // "file:line" of stress_span, for messages
};

struct AirfoilDeckSpec {
    double r_over_R = 0.0;
    std::filesystem::path file;  // C81, relative paths from the case file's folder
};

struct AeroSection {
    bool given = false;
    int blades = 2;
    std::optional<double> radius;  // m; default: hub radius + blade span
    double density = 1.225, speed_of_sound = 340.3;
    std::vector<double> r_over_R, chord_over_R, twist_deg;  // planform stations
    std::vector<AirfoilDeckSpec> airfoils;                   // none: thin airfoil (lift_slope, cd0)
    double lift_slope = 2.0 * M_PI, cd0 = 0.01;
    bool tip_loss = true, root_loss = true;
    std::string inflow = "bemt";  // hover: bemt | free_wake ([wake] table)
};

// Free wake of `hover` with aero.inflow = "free_wake" (aero/free_wake.hpp FreeWakeSettings).
struct WakeSection {
    std::string solution = "relaxation";  // relaxation | time_marching
    double azimuth_step_deg = 10.0;
    double turns = 6.0, far_wake_turns = 2.0;
    double tip_vortex_fraction = 0.8, release_radius_ratio = 0.5;
    bool root_vortex = false;
    double core_radius_over_chord = 0.1;
    std::string core_chord = "mean";      // mean | tip: the chord of r_c0 and the core-growth Reynolds number
    bool core_growth = true;
    double lamb_oseen_constant = 1.25643, turbulent_viscosity_ratio = 16.0;
    double dynamic_viscosity = 1.81e-5;   // Pa s
    double relaxation = 0.5, circulation_relaxation = 0.5, tolerance = 1e-4;
    bool predictor_corrector = false;
    int max_iterations = 300;
    int panels = 20;                      // lifting-line panels, clustered at the tip
};

struct HoverSection {
    double collective_start_deg = 2.0, collective_stop_deg = 24.0, collective_step_deg = 1.0;
    double climb_velocity = 0.0;
};

// Flight condition for `transient` and `trim` (hub frame: azimuth 0 downstream, CONTRACT.md).
struct FlightSection {
    bool given = false;
    double forward_speed = 0.0;          // m/s; or advance_ratio
    std::optional<double> advance_ratio;
    double shaft_tilt_deg = 0.0;         // forward tilt positive
    double climb_velocity = 0.0;         // m/s
    std::string inflow = "drees";        // uniform | drees | pitt_peters
    std::string unsteady = "quasi_steady";  // section airloads: quasi_steady | wagner | dynamic_stall
    bool apparent_mass = false;             // thin-airfoil non-circulatory loads on the 3D blade (transient)
};

// [body]: the hub body for `stability` (kind = "gimbal": shaft-free; "fixed": shaft-fixed, no body states).
// Index 0 = roll (about the hub X axis, downstream), 1 = pitch (about Y, the advancing side).
struct BodySection {
    std::string kind = "fixed";
    Eigen::Vector2d frequency_hz = Eigen::Vector2d::Zero();  // with the rotor as rigid masses; or stiffness
    Eigen::Vector2d stiffness = Eigen::Vector2d::Zero();     // N m / rad (when no frequency is given)
    Eigen::Vector2d damping_ratio = Eigen::Vector2d::Zero();
    Eigen::Vector2d inertia_kgm2 = Eigen::Vector2d::Zero();  // body alone, about the pivot
    double pivot_height_m = 0.0;                             // pivot below the hub centre
};

// [stability]: options of the `stability` command.
struct StabilitySection {
    bool dynamic_inflow = false;      // Pitt-Peters perturbation states in the linearization
    std::string hover_method = "auto";  // auto | multiblade | floquet (rotor system in hover)
    bool shaft_fixed_reference = false;  // with [body] gimbal: also the modes without the body
    double floquet_tolerance = 1e-6;     // relative exponent change at the step halving
    std::string floquet_integrator = "magnus4";  // magnus4 | rk4 (transition-matrix integrator)
    // Hover march start: "static" = the static aeroelastic equilibrium (falls back to "centrifugal" when it fails),
    // "centrifugal" = the centrifugal state without airloads (the march then settles the airloads' start transient).
    std::string hover_start = "static";
    // Dissimilar blades (one value per blade, empty = identical): frequency factor and added structural damping
    // ratio of the rotating modes named in mistuned_modes (empty = all modes).
    std::vector<double> blade_frequency_scale, blade_damping_ratio;
    std::vector<std::string> mistuned_modes;
};

struct TransientSection {
    double revolutions = 3.0;
    double azimuth_step_deg = 7.5;
    double rho_inf = 0.8;
    int max_iterations = 20;
    double tolerance = 1e-6;
    bool modified_newton = true;
    int anderson_depth = 5;  // Anderson mixing of modified Newton corrections (0 = plain)
    double rayleigh_mass = 0.0, rayleigh_stiffness = 0.0;  // C = a M + b K0
    bool aero = true;
    double collective_deg = 0.0, cyclic_cos_deg = 0.0, cyclic_sin_deg = 0.0;
    double periodic_tolerance = 1e-3;
    std::string periodic_solver = "march";  // march | extrapolation (reduced-rank, every extrapolation_revolutions) | delayed_feedback | slow_modes
    int slow_modes = 6;          // slow_modes: the lowest rotating modes extrapolated (Aitken) to the periodic response
    double feedback_gain = 0.2;  // delayed_feedback: c = gain x Omega
    int extrapolation_revolutions = 3;
    std::string coupling = "tight";         // tight (airloads at every Newton iterate) | staggered
    // Perturbation for stability: a 1 - cos pulse on a joint coordinate (pitch by default).
    std::string pulse_dof;               // "" (none) | tx | ty | tz | flap | lag | pitch
    double pulse_amplitude = 0.0;        // deg for angles, m for translations
    double pulse_start_rev = 1.0, pulse_duration_rev = 0.25;
    std::vector<std::string> identify;   // tip motions analysed after the pulse: flap | lag
    double identify_revolutions = 0.0;   // length of the analysed decay (default: to the end)
};

struct TrimSection {
    std::string target = "thrust";       // thrust | lift
    std::optional<double> thrust_n, ct_over_sigma, cl_over_sigma;
    std::string mode = "free_flight";    // free_flight (zero hub moments) | wind_tunnel (null 1/rev flapping)
    double collective_deg = 8.0, cyclic_cos_deg = 0.0, cyclic_sin_deg = 0.0;  // initial guess
    int max_iterations = 12;
    double tolerance = 2e-3;             // relative on the thrust target; moments relative to thrust x R
    int min_revolutions = 2, max_revolutions = 8;  // per trim evaluation (to periodic)
    double perturbation_deg = 0.5;       // finite-difference Jacobian
    std::string method = "newton";       // newton (periodic response per iteration) | autopilot (one march)
    double autopilot_gain = 0.8;
    int autopilot_revolutions = 2;       // revolutions between control corrections (autopilot)
    std::string jacobian = "finite_difference";  // finite_difference (of the aeroelastic response) | rigid_blade
    std::string start = "case";          // case (the *_deg keys) | rigid_blade (the equivalent rigid rotor's trim)
};

// A coaxial rotor: the case's rotor is the upper one; the lower one is the same blade and hub turning the
// other way, `spacing_over_radius` below. Each rotor's induced inflow is that of its own thrust plus a
// fraction of the other's (momentum interference, Leishman & Syal 2008): 1 = closely spaced rotors
// sharing one induced velocity field.
struct CoaxialSection {
    bool given = false;
    double spacing_over_radius = 0.17;     // Ingenuity (seed 002)
    double upper_interference = 1.0;       // share of the lower rotor's C_T in the upper rotor's inflow
    double lower_interference = 1.0;       // share of the upper rotor's C_T in the lower rotor's inflow
    int controls = 6;                      // 6: three per rotor; 5: shared lateral cyclic (seed 002)
    double lift_offset = 0.0;              // 5 controls: (M_roll,upper - M_roll,lower) / (L R)
    std::optional<double> lower_collective_deg, lower_cyclic_cos_deg, lower_cyclic_sin_deg;  // initial guesses
};

// Shake-and-decay test (`rotor3d transient` with a [shake] table): cyclic pitch excitation at a
// fixed-frame frequency, cut-off, identification of the lag decay (post/shake_decay.hpp).
struct ShakeSection {
    bool given = false;
    std::string excitation = "cyclic_cos";     // cyclic_cos | cyclic_sin | whirl
    std::string target = "regressing_lag";     // regressing_lag | progressing_lag (when no frequency_hz)
    std::optional<double> frequency_hz;        // fixed-frame excitation frequency (whirl: + with the rotor)
    double amplitude_deg = 0.5;
    std::optional<double> cycles;              // excitation length in fixed-frame cycles, or
    double duration_revolutions = 10.0;        // in revolutions
    std::optional<int> start_revolutions;      // settling march (at most; default [transient] revolutions), as `stability`
    double decay_revolutions = 20.0;
    double skip_revolutions = 0.5;             // after the cut-off, before the analysed record
    std::string signal = "tip_lag";            // tip_lag | root_lag_moment | tip_flap
};

struct CaseFile {
    std::filesystem::path path;
    std::string name;  // file stem: the default output folder out/<name>
    std::string title;
    std::vector<Material> materials;
    MeshSection mesh;
    RootSection root;
    RotorSection rotor;
    ModalSection modal;
    StaticSection statics;
    FanplotSection fanplot;
    StressSection stress;
    ConvergenceSection convergence;
    AeroSection aero;
    HoverSection hover;
    WakeSection wake;
    FlightSection flight;
    TransientSection transient;
    TrimSection trim;
    bool trim_given = false;
    CoaxialSection coaxial;
    BodySection body;
    StabilitySection stability;
    ShakeSection shake;
    std::vector<RigidBodySpec> rigid_bodies;
    std::vector<PointMassSpec> point_masses;
    // [[blade]]: one entry per blade of a rotor whose blades differ; each blade's overlay file (empty path: the
    // case's own blade). Empty: identical blades. readBladeCase gives blade b's case.
    std::vector<std::filesystem::path> blade_overlays;

    int materialIndex(const std::string& material_name) const;  // -1 if absent
};

// Throws InputError "FILE:LINE: key 'table.key': what is wrong; accepted: ..." on bad input.
CaseFile readCaseFile(const std::filesystem::path& path);
// Blade b's own case: the case file with blade b's [[blade]] overlay merged on top (tables key by key, arrays of
// tables whose entries all have a `name` entry by entry, anything else replaced). An overlay may only hold the
// blade's structure: [[material]], [mesh], [root], [[point_mass]], [[rigid_body]]. Without an overlay: the case.
CaseFile readBladeCase(const CaseFile& c, int blade);

}  // namespace rotor3d
