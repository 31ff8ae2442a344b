// solver/periodic_structure on the near-rigid articulated blade of tests/verification/data/rotor_body_ff_gimbal.toml
// (box 0.9 x 0.08 x 0.02 m, E = 7e11 Pa, flap and lag hinges at 0.1 m, lag spring 250 N m/rad):
// - a response that does not move (every sample the basis state, at rest) gives the constant-coefficient matrices
//   of the hover analysis (identity mass, Lambda, structuralModalMatrices' damping) to rounding;
// - a rigid flap rotation of the whole blade about the hinge is strain-free: the transported basis keeps its
//   stiffness, the untransported one sees the solid's shear stiffness (the reason for the transport).
#include <gtest/gtest.h>

#include <cmath>

#include "rotor3d/io/case_file.hpp"
#include "rotor3d/io/model.hpp"
#include "rotor3d/solver/aeroelastic_linearization.hpp"
#include "rotor3d/solver/periodic_structure.hpp"

namespace {
using namespace rotor3d;

struct Blade {
    CaseFile c = readCaseFile(std::string(ROTOR3D_SOURCE_DIR) + "/tests/verification/data/rotor_body_ff_gimbal.toml");
    Model model = buildModel(c);
    std::unique_ptr<StructuralSystem> system = makeStructuralSystem(model);
};

Eigen::MatrixXd projectedStiffness(const StructuralSystem& system, const RotatingFrame& frame, const ModalResult& b, const Eigen::VectorXd& u) {
    SymmetricMatrix K(system.pattern());
    Eigen::VectorXd r;
    system.assemble(u, false, frame, Eigen::VectorXd(), &K, r);
    const int m = static_cast<int>(b.reduced_shape.size());
    Eigen::MatrixXd P(m, m);
    for (int j = 0; j < m; ++j) {
        const Eigen::VectorXd Kx = K * b.reduced_shape[j];
        for (int i = 0; i < m; ++i) P(i, j) = b.reduced_shape[i].dot(Kx);
    }
    return P;
}

}  // namespace

TEST(PeriodicStructure, ResponseAtRestGivesTheConstantMatrices) {
    const Blade blade;
    const StructuralSystem& system = *blade.system;
    const RotatingFrame frame = rotatingFrame(blade.model, 600.0);
    // A rotating state: the blade coned by 3 deg about the flap hinge (not an equilibrium; any state will do).
    Eigen::VectorXd u = system.zeroState();
    u[system.dofs().jointDof(kJointFlap)] = 3.0 * M_PI / 180.0;
    system.updateSlaves(u);
    ModalOptions mo;
    mo.modes = 2;
    const ModalResult basis = solveModes(system, mo, u, frame, true);
    std::vector<AzimuthState> states(8);
    for (int j = 0; j < 8; ++j) states[j] = {2.0 * M_PI * j / 8, u, Eigen::VectorXd::Zero(u.size())};
    const auto samples = periodicStructuralSamples(system, frame, basis, u, states);
    const ModalMatrices old = structuralModalMatrices(system, frame, u, basis);
    ASSERT_EQ(samples.size(), 8u);
    // Observed: 7.4e-8 (mass), 4e-8 of Lambda, 7.4e-8 of the damping: the eigensolver's residual (tolerance 1e-10 on the
    // Ritz values) in the flap direction, amplified by the inverse-iteration step ((lambda_lag - sigma) / (lambda_flap - sigma)).
    // Tolerance 1e-6: well above that, far below the relative changes over a revolution in the peer cases (0.5-3 %).
    for (const StructuralSample& s : samples) {
        EXPECT_LT((s.mass - Eigen::MatrixXd::Identity(2, 2)).cwiseAbs().maxCoeff(), 1e-6);
        EXPECT_LT((s.stiffness - old.stiffness).cwiseAbs().maxCoeff(), 1e-6 * old.stiffness.cwiseAbs().maxCoeff());
        EXPECT_LT((s.damping - old.damping).cwiseAbs().maxCoeff(), 1e-6 * old.damping.cwiseAbs().maxCoeff());
        for (const Eigen::VectorXd& rate : s.shape_rate) EXPECT_LT(rate.cwiseAbs().maxCoeff(), 1e-9);
    }
}

TEST(PeriodicStructure, TransportKeepsARigidFlapRotationStrainFree) {
    const Blade blade;
    const StructuralSystem& system = *blade.system;
    const RotatingFrame still;  // not rotating: the flap mode is a zero-frequency rigid rotation, the lag one sits on its spring
    const Eigen::VectorXd u0 = system.zeroState();
    ModalOptions mo;
    mo.modes = 2;
    const ModalResult basis = solveModes(system, mo, u0, still, true);
    // The whole blade turned rigidly by 4 deg of flap about the hinge.
    const double beta = 4.0 * M_PI / 180.0;
    Eigen::VectorXd u1 = u0;
    u1[system.dofs().jointDof(kJointFlap)] = beta;
    system.updateSlaves(u1);
    const Eigen::Matrix3d R = jointRotation(system.joint()->sequence, Eigen::Vector3d(beta, 0.0, 0.0)).R;
    const Eigen::Vector3d h = system.joint()->hinge;
    for (std::size_t n = 0; n < system.mesh().nodeCount(); ++n) {
        const Eigen::Vector3d x = system.mesh().nodes[n];
        u1.segment<3>(3 * n) = h + R * (x - h) - x;
    }
    const Eigen::MatrixXd K0 = projectedStiffness(system, still, basis, u0);
    const Eigen::MatrixXd Kt = projectedStiffness(system, still, transportBasis(system, basis, u0, u1), u1);
    const Eigen::MatrixXd Kf = projectedStiffness(system, still, basis, u1);
    const double lag = 250.0;  // N m/rad: the lag spring, the scale of the physical stiffness
    std::printf("reference diag %.4g %.4g; transported %.4g %.4g; frozen %.4g %.4g (mass-normalized)\n", K0(0, 0), K0(1, 1), Kt(0, 0), Kt(1, 1),
                Kf(0, 0), Kf(1, 1));
    // Transported: the rigid rotation adds no strain (the lag spring acts about the turned axes: the same spring).
    // Observed: within 6e-3 (4.6e-6 of lambda_lag = 250 N m/rad / I_lag; the reference flap value itself is 7e-3, the
    // discretization's residual stiffness of the rigid rotation). Tolerance 1e-4 lambda_lag.
    const double lambda_lag = std::max(K0(0, 0), K0(1, 1));
    EXPECT_LT((Kt - K0).cwiseAbs().maxCoeff(), 1e-4 * lambda_lag) << lag;
    // Frozen: the reference modes on the turned blade strain the 7e11 Pa solid. Observed 9.6e7 = 7.5e4 lambda_lag.
    EXPECT_GT((Kf - K0).cwiseAbs().maxCoeff(), 100.0 * lambda_lag);
}
