#pragma once
// The structure linearized about every sampled azimuth of a periodic response, in a modal basis that follows
// the response (forward-flight Floquet: solver/aeroelastic_linearization, solver/rotor_system).
//
// Why the basis must move. The rotating modes are computed about one state u_ref of the response. Applied
// unchanged at another state, where the blade has flapped, lagged or pitched by a few degrees, a mode is no
// longer compatible with the deformed 3D solid: a root-joint rotation increment taken about the reference
// axes is not rigid about the current ones, a flap displacement normal to the reference blade axis stretches
// sections that have rotated. Projected on the state's tangent stiffness such a mode carries a spurious
// strain energy of order E (rotation change)^2 (measured: the flap mode of the near-rigid articulated
// blade of tests/verification/data/rotor_body_ff_gimbal.toml at 2500 Hz instead of 10.5 Hz with 2.9 deg of
// 1/rev flapping; the elastic ITR blade's modes 1-2 % stiff at mu 0.23).
//
// 1. Transport with the root joint (floating frame). Each node's modal displacement is split as in
//    x = h + t + R(theta) xi (hinge h, joint translation t, root-face rotation R, body-frame position xi):
//      dx = dt + sum_k dR_k R^T y dtheta_k + R dxi,   y = x - h - t,
//    dxi (the part relative to the joint frame) is taken from the mode at u_ref and the shape rebuilt at each
//    state from its joint angles (commanded ones included) and deformed positions; the root-face slaves
//    follow the joint's exact kinematics. Without a joint this step is the identity.
// 2. One inverse-iteration step with the state's tangent, phi <- (lambda_i - sigma) (K_T - sigma M)^-1 M phi
//    (sigma below the basis' eigenvalues): the stiff components a mode picks up when the blade bends or twists
//    elastically are scaled by (lambda_i - sigma) / (lambda_stiff - sigma). At u_ref the step returns the mode
//    (to the eigensolver's tolerance); a second step changes the ITR exponents by < 1e-3 relative.
//
// Moving-basis Galerkin. With dx = Phi(t) q in the linearized equations M dx'' + C dx' + K dx = 0 about the
// periodic state (M the mass, C = G + C_joint the Coriolis and joint damping, K = K_T the tangent with
// centrifugal and geometric stiffness, all about the state), Phi^T (.) gives
//   M_q = Phi^T M Phi,  C_q = Phi^T C Phi + 2 Phi^T M Phi',  K_q = Phi^T K Phi + Phi^T C Phi' + Phi^T M Phi''
// (Meirovitch, Computational Methods in Structural Dynamics 1980, ch. 7: time-dependent assumed modes). Phi'
// and Phi'' are fourth-order central differences over the equally spaced azimuth samples. M_q and K_q are
// reported in the delta form I + (M_q - M_q(u_ref)) and Lambda + (K_q - K_q(u_ref)): a sample at the basis
// state without motion reproduces the constant-coefficient (hover) matrices to rounding.
// Not included: the rate-dependent terms of the root-face slave kinematics (second derivatives of the joint
// map times the slaves' inertial forces; the root face lies at the hinge, its nodes carry little mass near
// the rotation axis). Cost per sample: one tangent and one mass assembly, one factorization, m solves.
#include <Eigen/Dense>
#include <vector>

#include "rotor3d/solver/modal_analysis.hpp"
#include "rotor3d/solver/structural_system.hpp"

namespace rotor3d {

// A state of the periodic response (full-length vectors).
struct AzimuthState {
    double azimuth = 0.0;  // rad
    Eigen::VectorXd u, v;  // displacement, velocity
};

// The structure at one azimuth sample: second-order modal matrices and the basis at that state with its time
// derivative (for the aerodynamic derivatives and the blade-body inertia about the same state).
struct StructuralSample {
    Eigen::MatrixXd mass, damping, stiffness;  // m x m
    ModalResult basis;                          // shapes (full) and reduced shapes at this state
    std::vector<Eigen::VectorXd> shape_rate;    // d(shape)/dt, full vectors (zero without motion)
};

// Step 1 alone: the basis (computed about `reference`) transported with the root joint to `state`.
ModalResult transportBasis(const StructuralSystem& system, const ModalResult& basis, const Eigen::VectorXd& reference,
                           const Eigen::VectorXd& state);

// One sample per state (equally spaced over one revolution, at least 5), about each state (see above);
// `reference` is the state the basis was computed about.
std::vector<StructuralSample> periodicStructuralSamples(const StructuralSystem& system, const RotatingFrame& frame,
                                                        const ModalResult& basis, const Eigen::VectorXd& reference,
                                                        const std::vector<AzimuthState>& states);

}  // namespace rotor3d
