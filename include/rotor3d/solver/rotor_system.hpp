#pragma once
// The rotor system for linearized stability: N blades in their rotating modal bases (blade b at
// psi + 2 pi b / N) coupled through FIXED-FRAME states: a hub body on a gimbal (roll alpha_x about the hub
// X axis, pitch alpha_y about Y, pivot a height h below the hub, spring/damper/inertia to ground per axis)
// and the Pitt-Peters 3-state dynamic inflow (lambda_0, lambda_s, lambda_c).
//
// Rotor-body coupling from Lagrange's equations (the ground/air resonance formulation of Hodges 1979,
// NASA TP-1452, and Johnson, Rotorcraft Aeromechanics 2013, ch. 16, here for a 3D modal blade): with the
// gimbal angles alpha (fixed frame) and R_b = R_z(-psi_b) (fixed -> blade components), the blade frame
// turns at Omega e_z + w_b, w_b = R_b alpha', and a blade point at rho = r + u from the pivot
// (rho0 = steady position + h e_z) has kinetic energy 1/2 int rho_m |(Omega e_z + w) x rho + u'|^2. To
// second order in (q, alpha) this adds, per blade,
//   T_qa = q'^T A w - Omega q^T B w + 1/2 w^T J w,    A_ik = Phi_i^T M (e_k x rho0),
//                                                       B_ik = Phi_i^T M (e_z rho0_k + e_k rho0_z),
//   J = the blade's inertia about the pivot (x, y block),
// and, from the second-order body rate about the shaft (roll then pitch gimbal: omega_z = alpha_x' alpha_y),
// Omega J_zz alpha_x' alpha_y: the gyroscopic moment of the spinning rotor. The blade equations get the
// mass coupling A R_b alpha'' and the damping coupling (A R_b' + Omega B R_b) alpha', the body the
// transpose mass coupling, (R_b'^T A^T - Omega R_b^T B^T) q' and -Omega R_b'^T B^T q. Undamped and without
// aerodynamics the system is Hamiltonian: det Phi(T) = 1 and the stable exponents are imaginary (tests).
//
// Aerodynamics (per blade, linearized about the periodic state): generalized forces, moments about the
// pivot and the rotor loads (C_T, -C_L, -C_M) by central differences of the blade-element airloads with
// respect to q, q', the hub angular velocity w (rigid velocity field w x rho0 of the blade's nodes), the
// inflow states, and, in forward flight, the body pitch (a change of the shaft angle of the freestream).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "rotor3d/solver/aeroelastic_linearization.hpp"
#include "rotor3d/solver/floquet.hpp"

namespace rotor3d {

// One blade's inertial coupling to the hub angular motion, in the rotating hub axes (radial, tangential,
// rotation axis = hubAxes at psi = 0: with precone, not the blade coordinates).
struct BladeBodyInertia {
    Eigen::MatrixXd A;  // m x 2
    Eigen::MatrixXd B;  // m x 2
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();  // inertia tensor about the pivot, blade coordinates
    double mass = 0.0;
    // About a moving state (forward flight, moving basis Phi(t), nodal velocity x0'): T_qa gains q^T F w with
    // F_ik = Phi_i'^T M (e_k x rho0) + Phi_i^T M (x0' x e_k) (from dx' = Phi q' + Phi' q and x0' . (w x dx)).
    // Zero (empty) about a steady state.
    Eigen::MatrixXd F;  // m x 2
};
// `state`: the state the (possibly transported) basis belongs to. With `shape_rate` and `velocity` (full vectors:
// the basis' time derivative and the state's velocity) also F.
BladeBodyInertia bladeBodyInertia(const StructuralSystem& system, const RotatingFrame& frame, const Eigen::VectorXd& state,
                                  const ModalResult& basis, double pivot_height, const std::vector<Eigen::VectorXd>* shape_rate = nullptr,
                                  const Eigen::VectorXd* velocity = nullptr);

// Gimbal body, fixed frame: index 0 = roll (about the hub X axis, downstream), 1 = pitch (about Y, the
// advancing side). Inertia of the body alone (the rotor's comes from the blades).
struct GimbalBody {
    bool enabled = false;
    Eigen::Vector2d inertia = Eigen::Vector2d::Zero();    // kg m^2
    Eigen::Vector2d stiffness = Eigen::Vector2d::Zero();  // N m / rad
    Eigen::Vector2d damping = Eigen::Vector2d::Zero();    // N m s / rad
    double pivot_height = 0.0;                            // m, pivot below the hub centre
};

// Rotor inertia about the gimbal axes as N rigid blades (non-rotating average over azimuth): N/2 (J_xx + J_yy).
double rotorTiltInertia(const BladeBodyInertia& blade, int blades);
// Stiffness and damping of one axis from a frequency and damping ratio with the rotor as rigid masses:
// k = (2 pi f)^2 (I_body + I_rotor), c = 2 zeta sqrt(k (I_body + I_rotor)).
void gimbalAxisFromFrequency(GimbalBody& body, int axis, double frequency_hz, double damping_ratio, double rotor_inertia);

// Packed per-blade aerodynamic derivatives at one azimuth, (m + 5) x (2 m + 6):
// rows  [0, m) generalized forces Q, [m, m+2) moments about the pivot (blade x, y), [m+2, m+5) the rotor
//       loads (thrust, M_x / R, -M_y / R) / (rho pi R^2 (Omega R)^2) in the hub frame (Pitt-Peters inputs);
// cols  [0, m) q, [m, 2m) q', [2m, 2m+2) w (hub angular velocity, blade coordinates), [2m+2, 2m+5) the
//       inflow states (lambda_0, lambda_s, lambda_c), 2m+5 the body pitch angle (forward flight only).
// Pivot moments and w in the rotating hub axes (as BladeBodyInertia).
Eigen::MatrixXd bladeAeroDerivatives(const StructuralSystem& system, const RotatingFrame& frame, const BladeAirloads& airloads,
                                     const InducedInflow& inflow, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                                     const ModalResult& basis, double psi, double pivot_height, bool tilt,
                                     const std::vector<Eigen::VectorXd>* shape_rate = nullptr);  // moving basis: q phi moves at q phi'

// One blade's own linearization: a blade with its own mesh, materials or root joint ([[blade]] overlay in the case)
// has its own modal matrices, periodic structure, blade-body inertia and aerodynamic derivatives, in its own modal
// basis of the same size and mode order as the reference blade's (the fields of RotorSystemInput, for this blade).
struct BladeLinearization {
    Eigen::MatrixXd stiffness, damping;             // m x m
    std::vector<Eigen::MatrixXd> structure;         // forward flight: [M C K] per azimuth sample (or empty)
    std::vector<BladeBodyInertia> inertia_samples;  // forward flight with the body
    BladeBodyInertia inertia;                       // with the body
    std::vector<Eigen::MatrixXd> aero;              // bladeAeroDerivatives per azimuth sample (same azimuths)
};

struct RotorSystemInput {
    int blades = 1;
    double omega = 0.0;
    Eigen::MatrixXd blade_stiffness, blade_damping;  // m x m structural (Lambda, Coriolis + joint damping)
    // Forward flight: the structure about each azimuth of the periodic state, at the azimuths of `aero`
    // (periodicStructuralSamples; the blade's mass, damping, stiffness as [M C K], m x 3m) and the blade-body
    // inertia about the same states (with F), interpolated in azimuth like the aerodynamic samples. Empty: the
    // constant blade_stiffness, blade_damping, identity mass and `inertia`. blade_stiffness / blade_damping and
    // `inertia` stay the reference (mistuning, rotor tilt inertia, body scaling).
    std::vector<Eigen::MatrixXd> structure;
    std::vector<BladeBodyInertia> inertia_samples;
    // Dissimilar (mistuned) blades: per blade, additions to blade_stiffness and blade_damping (m x m each);
    // empty = identical blades. Dissimilar blades break the blade symmetry: Floquet integrates a whole
    // revolution and hover has no constant-coefficient multiblade form.
    std::vector<Eigen::MatrixXd> stiffness_change, damping_change;
    // Blades with their own model: one entry per blade (all N) replacing the reference blade's fields above
    // (blade_stiffness, blade_damping, structure, inertia_samples, inertia, aero), which are then unused;
    // stiffness_change / damping_change still add on top. Empty: every blade is the reference blade.
    std::vector<BladeLinearization> own_blades;
    GimbalBody body;
    BladeBodyInertia inertia;  // used with the body
    // Aerodynamic samples (bladeAeroDerivatives) at equally spaced azimuths over one revolution starting at
    // `first_azimuth`; one sample = constant (hover); none = no aerodynamics.
    std::vector<Eigen::MatrixXd> aero;
    double first_azimuth = 0.0;
    bool dynamic_inflow = false;
    Eigen::Matrix3d inflow_mass = Eigen::Matrix3d::Identity();   // Pitt-Peters M
    Eigen::Matrix3d inflow_matrix = Eigen::Matrix3d::Zero();     // d(dx)/dpsi = inflow_matrix dx + M^-1 loads
};

// First-order system x' = A(t) x of period 2 pi / Omega. State layout: [q_0 .. q_{N-1}, abar, q_0' .. q_{N-1}',
// abar', lambda], with the body angles scaled to abar_k = s_k alpha_k, s_k = sqrt((rigid-rotor + body inertia) / N)
// (the body's kinetic energy per blade, in the units of one blade's mass-normalized q: the Floquet mode
// identification, on blade 0's rows and the body rows, then weighs blade and body motion fairly).
class RotorSystem {
public:
    explicit RotorSystem(RotorSystemInput input);
    int states() const { return 2 * second_order_ + inflow_; }
    int modes() const { return m_; }
    int blades() const { return input_.blades; }
    bool hasBody() const { return body_ > 0; }
    bool hasInflow() const { return inflow_ > 0; }
    bool identicalBlades() const { return !dissimilar_; }
    int bodyRow(int axis) const { return input_.blades * m_ + axis; }  // abar_axis
    int inflowRow(int k) const { return 2 * second_order_ + k; }
    double bodyScale(int axis) const { return scale_[axis]; }
    double tiltInertia(int axis) const;  // body + rigid rotor (the sum over the blades' own inertias)
    double period() const { return 2.0 * M_PI / input_.omega; }
    void evaluate(double t, Eigen::MatrixXd& A) const;  // thread-safe
    // (S x)[i] = x[shift[i]]: blade b takes blade b + 1's states, body and inflow states map to themselves.
    std::vector<int> bladeShift() const;
    // Multiblade transformation x_R = T(psi) x_F of the blade states (q and q' blocks), identity elsewhere.
    Eigen::MatrixXd multibladeTransform(double psi) const;
    Eigen::MatrixXd multibladeTransformDerivative(double psi) const;  // d T / d psi

private:
    RotorSystemInput input_;
    int m_ = 0, body_ = 0, inflow_ = 0, second_order_ = 0;
    Eigen::Vector2d scale_ = Eigen::Vector2d::Ones();
    // Per distinct blade model (one for identical blades): its constant matrices and periodic interpolants.
    struct BladeTerms {
        Eigen::MatrixXd stiffness, damping;
        BladeBodyInertia inertia;
        PeriodicMatrixInterpolant aero, structure;  // structure: [M C K A B F; J], (m + 3) x (3 m + 6)
    };
    std::vector<BladeTerms> terms_;
    std::vector<int> blade_terms_;  // blade -> terms_ index
    bool has_aero_ = false, has_structure_ = false;
    bool dissimilar_ = false;
};

// One mode of the rotor system.
struct RotorSystemMode {
    std::string kind;        // "blade", "body" or "inflow"
    std::string label;       // blade: the basis label (lag1, flap1, ...); body: body_roll / body_pitch; inflow
    std::string coordinate;  // blade: collective | regressing | progressing | differential | cyclic<n>_... | blade (dissimilar
                             // blades: > 90 % on one blade, fixed frame = rotating frame); body/inflow: ""
    int basis_mode = -1;
    double decay_rate = 0.0;                                  // Re s, 1/s
    double fixed_hz = 0.0, fixed_damping_ratio = 0.0;         // fixed frame
    double rotating_hz = 0.0, rotating_damping_ratio = 0.0;   // rotating frame (blade modes; = fixed otherwise)
    double body_fraction = 0.0;    // share of the body in the eigenvector's displacement energy
    double inflow_fraction = 0.0;  // |lambda part| / |eigenvector| (unit-norm state vector)
    int harmonic = 0;              // Floquet: identified harmonic
    int blade = -1;                // dissimilar blades: the blade with the largest share of the blade motion (-1: identical)
    double blade_share = 0.0;      // that blade's share of the blade displacement energy
};

struct RotorSystemResult {
    std::string method;  // "multiblade_eigen" or "floquet"
    std::vector<RotorSystemMode> modes;  // by fixed-frame frequency
    int states = 0;
    int rk4_steps = 0;
    double step_change = 0.0;
    double seconds = 0.0;
    double integrated_revolutions = 0.0;
    double max_multiplier_product_error = 0.0;  // |prod |lambda| - exp(int tr A)| (Liouville), Floquet only
};

// Hover with N >= 3 identical blades: constant-coefficient eigen-analysis in multiblade coordinates
// (A_F = T^-1 (A_R T - T'), Coleman & Feingold 1958). Throws if N < 3 or the blades differ.
RotorSystemResult multibladeEigenModes(const RotorSystem& system, const std::vector<std::string>& labels);
// Any N, hover or forward flight: Floquet over 1/N rev with the blade shift (floquetAnalysisCyclic); dissimilar
// blades over the whole revolution (floquetAnalysis). Dissimilar blades' modes are identified on the blade
// that moves most (its rows, the body rows), their multiblade coordinate from all blades as for identical ones.
RotorSystemResult floquetRotorModes(const RotorSystem& system, const std::vector<std::string>& labels, const FloquetOptions& options = {});

}  // namespace rotor3d
