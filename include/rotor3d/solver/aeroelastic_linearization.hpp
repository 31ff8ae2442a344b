#pragma once
// Constant-coefficient aeroelastic stability in hover: the structure about its steady rotating state,
// projected on a basis of its real rotating modes (Galerkin), plus the quasi-steady aerodynamic
// stiffness and damping from central differences of the blade-element airloads along each mode
// (inflow frozen at its steady value), and the first-order eigenproblem
//   s^2 q + s (G + C + C_a) q + (Lambda + K_a) q = 0
// (e.g. Johnson, Rotorcraft Aeromechanics 2013, ch. 15: hover flap-lag stability with quasi-steady aerodynamics).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "rotor3d/solver/blade_airloads.hpp"
#include "rotor3d/solver/floquet.hpp"
#include "rotor3d/solver/modal_analysis.hpp"
#include "rotor3d/solver/periodic_structure.hpp"

namespace rotor3d {

struct AeroelasticMode {
    double frequency_hz = 0.0;  // damped, |Im s| / 2 pi
    double damping_ratio = 0.0; // -Re s / |s|
    std::string label;          // of the basis mode that dominates it
    int basis_mode = 0;
};

// `basis`: real modes about `steady` (mass normalized, full shapes); `psi`: azimuth of the evaluation
// (any in hover). Modes sorted by frequency; non-oscillatory roots are reported with frequency 0.
std::vector<AeroelasticMode> hoverAeroelasticModes(const StructuralSystem& system, const RotatingFrame& frame,
                                                   const BladeAirloads& airloads, const InducedInflow& inflow,
                                                   const Eigen::VectorXd& steady, const ModalResult& basis,
                                                   const std::vector<std::string>& basis_labels, double psi = 0.0);

// Second-order modal matrices q'' + C q' + K q = 0 in the basis.
struct ModalMatrices {
    Eigen::MatrixXd stiffness, damping;
};
// Structural part: Lambda = diag(omega_i^2) of the basis, Coriolis and joint damping projected about `reference`.
ModalMatrices structuralModalMatrices(const StructuralSystem& system, const RotatingFrame& frame, const Eigen::VectorXd& reference,
                                      const ModalResult& basis);
// Quasi-steady aerodynamic part -dQ/dq, -dQ/dq' at azimuth psi about the state (u, v), central differences
// of the blade-element airloads along each basis mode (inflow frozen). `shape_rate` (moving basis, one full
// vector per mode): a displacement q phi comes with the velocity q phi', part of the stiffness column.
ModalMatrices aerodynamicModalMatrices(const StructuralSystem& system, const RotatingFrame& frame, const BladeAirloads& airloads,
                                       const InducedInflow& inflow, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                                       const ModalResult& basis, double psi, const std::vector<Eigen::VectorXd>* shape_rate = nullptr);

// Forward flight: the blade's periodic system x' = A(t) x, x = (q, q'),
// A = [0 I; -M_s^-1 (K_s + K_a) -M_s^-1 (C_s + C_a)], sampled at the azimuths of the marched periodic response,
// each about its own state u(psi), v(psi): the structure in the basis transported to that state
// (periodicStructuralSamples), the aerodynamics about the local flow of the response (e.g. the lag damping on
// the drag), trigonometrically interpolated in between, and its Floquet analysis.
struct FloquetAeroelasticMode {
    double frequency_hz = 0.0;        // rotating frame, identified (dominant harmonic of the eigenvector)
    double damping_ratio = 0.0;       // rotating frame, -Re eta / |eta|
    double decay_rate = 0.0;          // Re eta, 1/s
    int harmonic = 0;                 // the k/rev added to the principal frequency
    double dominant_fraction = 1.0;
    std::string label;                // of the basis mode that dominates the eigenvector (displacements at psi = 0)
    int basis_mode = 0;
    // Rotor system: the exponents of uncoupled identical blades repeat once per multiblade coordinate
    // (collective, cyclics, differential); they are merged into one mode and counted here.
    int multiblade_copies = 1;
    // Fixed frame (multiblade coordinates of N identical blades): collective/differential at the rotating
    // frequency, cyclic at |f - 1/rev| (regressing) and f + 1/rev (progressing), with their damping ratios.
    double regressing_hz = 0.0, progressing_hz = 0.0;
    double regressing_damping_ratio = 0.0, progressing_damping_ratio = 0.0;
};

struct FloquetAeroelasticResult {
    std::vector<FloquetAeroelasticMode> modes;  // by rotating-frame frequency
    int rk4_steps = 0;
    double step_change = 0.0;
    double linearization_seconds = 0.0, floquet_seconds = 0.0;
    int rotor_states = 0;    // size of the integrated first-order system
    double integrated_revolutions = 1.0;  // 1, or 1/N with the rotor system's blade symmetry
};

// `rotor_blades` <= 1: the one blade over a revolution (exact for identical blades not coupled through the
// hub, inflow frozen, as here). > 1: the N-blade rotor (blade b at psi + 2 pi b / N) over 1/N revolution with
// the blade shift (floquetAnalysisIdenticalBlades): the exponents once per multiblade coordinate.
// `basis_state`: the state the basis was computed about (default: the periodic state nearest azimuth 0).
FloquetAeroelasticResult forwardFlightAeroelasticModes(const StructuralSystem& system, const RotatingFrame& frame,
                                                       const BladeAirloads& airloads, const InducedInflow& inflow,
                                                       const std::vector<AzimuthState>& periodic_states, const ModalResult& basis,
                                                       const std::vector<std::string>& basis_labels, int rotor_blades = 1,
                                                       const FloquetOptions& options = {}, const Eigen::VectorXd* basis_state = nullptr);

}  // namespace rotor3d
