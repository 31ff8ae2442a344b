#pragma once
// Aerodynamic loads on the 3D blade mesh for the time-domain aeroelastic analysis: each constant-X
// node plane of the mesh outboard of the aerodynamic root is a blade-element station. Per station:
// section kinematics from a rigid fit of the plane's nodes (Kabsch 1976: rotation, translation and
// their rates), the air velocity in the rotating blade frame (rotation, forward flight with shaft
// tilt, climb, induced inflow), quasi-steady airloads with the angle of attack at the 3/4-chord point
// (Theodorsen's quasi-steady limit, Leishman 2006 sec. 8.8) from C81 decks, and the force and
// pitching moment spread back on the plane's nodes (force equally, moment through the node lever arms).
// Optionally unsteady (setUnsteadyModel): the Wagner lag (Jones' states) or the Leishman-Beddoes dynamic
// stall of the circulatory cl (and cm), with per-station states committed once per converged time step.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "rotor3d/aero/airfoil_table.hpp"
#include "rotor3d/aero/dynamic_stall.hpp"
#include "rotor3d/aero/inflow.hpp"
#include "rotor3d/meshing/mesh.hpp"
#include "rotor3d/solver/structural_system.hpp"

namespace rotor3d {

// Hub-frame unit vectors (downstream X_h, advancing side Y_h, shaft Z_h) in blade coordinates when the
// blade is at azimuth psi.
Eigen::Matrix3d hubAxes(const RotatingFrame& frame, double psi);

// Section coefficients at a spanwise position r/R (decks blended in r/R, or one analytic table).
using SectionCoefficientFn = std::function<aero::SectionCoefficientValues(double r_over_R, double alpha_rad, double mach)>;

struct FlightCondition {
    double omega = 0.0;          // rad/s
    double radius = 0.0;         // rotor radius R [m]
    int blades = 2;
    double density = 1.225;      // kg/m^3
    double speed_of_sound = 340.3;
    double forward_speed = 0.0;  // m/s (along the hub frame's downstream direction, azimuth 0)
    double shaft_tilt = 0.0;     // rad, forward tilt positive (the freestream then blows down through the disk)
    double climb_velocity = 0.0; // m/s along the hub axis
    double advanceRatio() const { return forward_speed * std::cos(shaft_tilt) / (omega * radius); }
    // Freestream through the disk / Omega R, positive down: mu tan(alpha_s) + V_c / Omega R.
    double freestreamInflow() const { return (forward_speed * std::sin(shaft_tilt) + climb_velocity) / (omega * radius); }
};

// Induced inflow over the disk, lambda_i(r, psi) = l0 + ls r sin psi + lc r cos psi (ratios of Omega R, positive down).
struct InducedInflow {
    Eigen::Vector3d state = Eigen::Vector3d::Zero();  // (lambda_0, lambda_s, lambda_c)
    double tip_loss_radius = 1.0;                      // B: no lift outboard of r/R = B
    // Optional table over the disk (a free wake): lambda at azimuth steps k 2 pi / table_steps and radii
    // table_r (r/R, increasing), [k * table_r.size() + j], bilinear, periodic in azimuth; added to the
    // linear part.
    std::vector<double> table_r, table;
    int table_steps = 0;
    double at(double r, double psi) const {
        const double linear = aero::PittPetersInflow::inflowAt(state, r, psi);
        return table_steps > 0 ? linear + tableAt(r, psi) : linear;
    }
    double tableAt(double r, double psi) const;
};

// The section model of the stations: quasi-steady (the default), Wagner lag, Leishman-Beddoes dynamic stall.
enum class UnsteadyAirloads { quasi_steady, wagner, dynamic_stall };
// "quasi_steady" | "wagner" | "dynamic_stall"; InputError otherwise.
UnsteadyAirloads parseUnsteadyAirloads(const std::string& name);

// Rigid fit of one station's node plane at a state (u, v), blade frame.
struct StationKinematics {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean of the deformed node positions
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // mean of the node velocities
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // Kabsch: undeformed -> deformed plane
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // least-squares rigid rate about the centroid
};

struct StationLoad {
    double radius = 0.0;  // m from the hub axis (undeformed)
    double width = 0.0;   // m of span the station carries
    double chord = 0.0;
    double alpha = 0.0, mach = 0.0, cl = 0.0, cd = 0.0, cm = 0.0;
    double effective_alpha = 0.0;  // lagged angle (= alpha quasi-steady)
    double separation = 1.0;       // dynamic stall: f'' (1 otherwise)
    double vortex_lift = 0.0;      // dynamic stall: vortex cl
    double inflow = 0.0;  // lambda_i at the station
    Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N, blade frame, on the station (not per length)
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // N m about the station centroid, blade frame
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // deformed, blade frame
    Eigen::Vector3d quarter_chord = Eigen::Vector3d::Zero();  // deformed, blade frame
};

// Rotor-level resultants of one blade at an instant, hub frame (Z along the shaft, X downstream).
struct BladeAeroResultant {
    double thrust = 0.0;          // N along the hub axis
    double torque = 0.0;          // N m about the hub axis (aerodynamic drag torque, positive resisting)
    Eigen::Vector3d hub_moment = Eigen::Vector3d::Zero();  // N m about the hub centre, hub frame
    Eigen::Vector3d hub_force = Eigen::Vector3d::Zero();
};

class BladeAirloads {
public:
    // root_over_R: no stations inboard of it (the aerodynamic root cut-out). `hub_point` and `axis`:
    // the rotation axis in blade coordinates (RotatingFrame).
    BladeAirloads(const Mesh& mesh, const RotatingFrame& frame, FlightCondition flight, SectionCoefficientFn coefficients,
                  double root_over_R);

    // Nodal forces (full-length vector, node entries) for the state (u, v) at blade azimuth psi; with the
    // accelerations `a` (rotating frame) and setApparentMass(true) also the non-circulatory (apparent-mass) loads.
    void nodalForces(double psi, const Eigen::VectorXd& u, const Eigen::VectorXd& v, const InducedInflow& inflow,
                     Eigen::VectorXd& force, std::vector<StationLoad>* stations = nullptr,
                     const Eigen::VectorXd* a = nullptr) const;
    // Thin-airfoil apparent mass per station (strip theory; Theodorsen 1935, Leishman 2006 ch. 8):
    // L = pi rho b^2 (U alpha' - w''_mid) along the section normal (the rate part at the 3/4 chord) and the couple
    // -pi rho b^4 alpha'' / 8, from the rigid fit of the station's node accelerations and velocities.
    void setApparentMass(bool on) { apparent_mass_ = on; }
    bool apparentMass() const { return apparent_mass_; }
    BladeAeroResultant resultant(double psi, const std::vector<StationLoad>& stations) const;

    // Quasi-steady aerodynamic damping of each station's plunge, 1/2 rho c dr a Omega r n n^T (lift slope
    // a = 2 pi), lumped equally on its nodes: for the Newton iteration matrix only.
    std::vector<std::pair<int, Eigen::Matrix3d>> iterationDamping() const;
    std::size_t stationCount() const { return stations_.size(); }
    // Undeformed station geometry: distance from the rotation axis (m) and geometric pitch of the chord line
    // (rad, nose up +), the pitch the airloads see at zero joint command.
    double stationRadius(std::size_t station) const { return stations_.at(station).radius; }
    double stationPitch(std::size_t station) const;
    const std::vector<int>& stationNodes(std::size_t station) const { return stations_.at(station).nodes; }
    // The rigid fit of a station's nodes (what nodalForces uses).
    StationKinematics stationKinematics(std::size_t station, const Eigen::VectorXd& u, const Eigen::VectorXd& v) const;

    // Unsteady section model; resets the committed states (the next evaluation starts in steady flow).
    // Dynamic stall: per station, the zero entries of `stall` are filled from the station's
    // coefficients at its nominal Mach number Omega r / a (dynamicStallParametersFromTable).
    void setUnsteadyModel(UnsteadyAirloads model, const aero::DynamicStallParameters& stall = {});
    UnsteadyAirloads unsteadyModel() const { return unsteady_; }
    // Commits every station's unsteady state at the converged state (psi, u, v, inflow) reached a time
    // dt after the previous commit; nodalForces at a later psi integrates from it over (psi - psi_c) / Omega.
    // Call once per converged step. A psi before the last commit (a restart, a restored snapshot)
    // restarts the states in steady flow. No-op for quasi-steady. Const: the states are the history of
    // the converged trajectory, not configuration (mutable; not to be called concurrently with nodalForces).
    void commitStep(double psi, const Eigen::VectorXd& u, const Eigen::VectorXd& v, const InducedInflow& inflow,
                    double dt) const;
    // The committed unsteady states, for snapshots and checkpoints: restoring them continues the unsteady
    // aerodynamics where they were (instead of restarting it in steady flow). Sizes must match.
    struct UnsteadyMemory {
        std::vector<aero::DynamicStallState> stations;
        double psi = 0.0;
        bool valid = false;  // false: nothing committed yet
    };
    UnsteadyMemory unsteadyMemory() const { return {committed_, committed_psi_, has_commit_}; }
    void restoreUnsteadyMemory(const UnsteadyMemory& memory) const;
    const FlightCondition& flight() const { return flight_; }
    void setFlight(const FlightCondition& f) { flight_ = f; }
    Eigen::Matrix3d hubAxes(double psi) const { return rotor3d::hubAxes(frame_, psi); }
    double solidity() const { return solidity_; }

private:
    struct Station {
        std::vector<int> nodes;
        Eigen::Vector3d centroid0;
        Eigen::Vector3d chord0, normal0;  // undeformed unit chord (toward the LE) and section normal (up)
        double quarter_chord_offset = 0;  // quarter chord position along chord0 from the centroid
        double chord = 0, radius = 0, width = 0;
        double lever_sum = 0;             // sum |d_i|^2 in the section plane (moment spreading)
    };
    // Station geometry and air velocity at a state; the shared part of nodalForces and commitStep.
    struct SectionFlow {
        StationKinematics kinematics;
        Eigen::Vector3d chord_dir, span_dir, quarter_chord, relative_air;  // relative_air: in-plane, at 3/4 chord
        double speed = 0.0, alpha = 0.0, r_over_R = 0.0, inflow = 0.0;
    };
    SectionFlow sectionFlow(std::size_t station, double psi, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                            const InducedInflow& inflow) const;
    // Unsteady coefficients of a station from `start` over time_step (cv: the table values at alpha).
    aero::SectionCoefficientValues unsteadyCoefficients(std::size_t station, const SectionFlow& flow, double mach,
                                                        const aero::SectionCoefficientValues& cv,
                                                        const aero::DynamicStallState& start, double time_step,
                                                        aero::DynamicStallState& end, StationLoad& load) const;

    const Mesh& mesh_;
    RotatingFrame frame_;
    FlightCondition flight_;
    SectionCoefficientFn coefficients_;
    std::vector<Station> stations_;
    double solidity_ = 0.0;
    UnsteadyAirloads unsteady_ = UnsteadyAirloads::quasi_steady;
    bool apparent_mass_ = false;
    std::vector<aero::DynamicStallParameters> stall_parameters_;  // per station (slope also for Wagner)
    mutable std::vector<aero::DynamicStallState> committed_;     // per station, at committed_psi_
    mutable double committed_psi_ = 0.0;
    mutable bool has_commit_ = false;
};

}  // namespace rotor3d
