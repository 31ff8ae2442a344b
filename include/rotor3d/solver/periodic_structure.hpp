#pragma once
// The structure linearized about every sampled azimuth of a periodic response, in a modal basis that follows
// the root joint's rigid rotation (forward-flight Floquet: solver/aeroelastic_linearization, solver/rotor_system).
//
// Basis transport. The rotating modes are computed about one state u_ref of the response. A mode's root-joint
// rotation increment is a rigid rotation about the joint axes of the CURRENT configuration: applied unchanged
// (as nodal displacements of u_ref) at another state, where the blade has flapped or pitched by a few degrees,
// it is no longer rigid and the 3D solid's tangent stiffness sees a large spurious strain (about E (dtheta)^2 per
// unit rotation). Each node's modal displacement is therefore split as in a floating-frame description,
// x = h + t + R(theta) xi (hinge h, joint translation t, joint rotation R, body-frame position xi):
//   dx = dt + sum_k dR_k R^T y dtheta_k + R dxi,   y = x - h - t,
// dxi (the elastic part) is taken from the mode at u_ref and the shape rebuilt at each state from its joint
// angles and deformed positions (slaves through the joint's exact kinematics). Without a joint the basis is
// not transported.
//
// Moving-basis Galerkin. With dx = Phi(t) q in the linearized equations M dx'' + C dx' + K dx = 0 about the
// periodic state (M the mass, C = G + C_joint the Coriolis and joint damping, K = K_T the tangent with
// centrifugal and geometric stiffness, all about the state), Phi^T (.) gives
//   M_q = Phi^T M Phi,  C_q = Phi^T C Phi + 2 Phi^T M Phi',  K_q = Phi^T K Phi + Phi^T C Phi' + Phi^T M Phi''
// (e.g. Meirovitch, Computational Methods in Structural Dynamics 1980, ch. 7: time-dependent assumed modes);
// Phi' and Phi'' follow from the state's velocity and acceleration (central differences of the transport
// along u + s v + s^2 / 2 a). Reported in the delta form M_q - M_q(u_ref) + I and K_q - K_q(u_ref) + Lambda,
// so that a sample at the basis state reproduces the constant-coefficient (hover) matrices to rounding.
// Not included: the rate-dependent terms of the root-face slave kinematics (the second derivatives of the
// joint map times the slaves' inertial forces; the root face lies at the hinge, its nodes carry a small mass
// near the rotation axis).
#include <Eigen/Dense>
#include <vector>

#include "rotor3d/solver/modal_analysis.hpp"
#include "rotor3d/solver/structural_system.hpp"

namespace rotor3d {

// A state of the periodic response (full-length vectors).
struct AzimuthState {
    double azimuth = 0.0;     // rad
    Eigen::VectorXd u, v, a;  // displacement, velocity, acceleration (a empty: zero)
};

// The structure at one azimuth sample: second-order modal matrices and the transported basis with its time
// derivative (for the aerodynamic derivatives and the blade-body inertia about the same state).
struct StructuralSample {
    Eigen::MatrixXd mass, damping, stiffness;  // m x m
    ModalResult basis;                          // shapes (full) and reduced shapes at this state
    std::vector<Eigen::VectorXd> shape_rate;    // d(shape)/dt, full vectors (zero without motion)
};

// The basis (computed about `reference`) transported to `state` (ModalResult with shape and reduced_shape only).
ModalResult transportBasis(const StructuralSystem& system, const ModalResult& basis, const Eigen::VectorXd& reference,
                           const Eigen::VectorXd& state);

// One sample per state, about each state (see above); `reference` is the state the basis was computed about.
std::vector<StructuralSample> periodicStructuralSamples(const StructuralSystem& system, const RotatingFrame& frame,
                                                        const ModalResult& basis, const Eigen::VectorXd& reference,
                                                        const std::vector<AzimuthState>& states);

}  // namespace rotor3d
