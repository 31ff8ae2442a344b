#pragma once
// Floquet analysis of a linear system with periodic coefficients, x' = A(t) x, A(t + T) = A(t)
// (Floquet 1883; for rotors Peters & Hohenemser 1971, J. AHS 16(2)): the transition matrix over one
// period (the monodromy matrix) by a fixed-step 4th-order integrator (the 2-point Gauss Magnus method with
// matrix exponentials by default, classical RK4 on request) with a step-halving convergence check, its
// eigenvalues lambda (characteristic multipliers) -> exponents eta = ln(lambda) / T, whose imaginary part
// is fixed only up to k 2 pi / T. The ambiguity is resolved from the Floquet eigenvector: the periodic
// part p(t) = exp(-eta t) x(t) of the eigensolution is Fourier-analysed and the frequency taken as the
// one of its dominant harmonic (Peters 1995, "Fast Floquet theory and trim for multi-bladed rotorcraft",
// J. AHS 40(4); Bauchau & Nikishkov 2001, J. Guid. Control Dyn. 24(3): mode identification).
// With N identical blades the rotor system has the blade-index symmetry A(t + T/N) = S A(t) S^-1
// (S the blade shift); then only [0, T/N] is integrated and Phi(T) = (S^-1 Phi(T/N))^N (McVicar &
// Bradley 1995, J. AHS 40(3)).
#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <vector>

namespace rotor3d {

// Fills A (n x n, already sized) at time t. One thread at a time, except floquetAnalysisIdenticalBlades.
using PeriodicSystemFn = std::function<void(double t, Eigen::MatrixXd& A)>;

// magnus4: Omega = h/2 (A1 + A2) + sqrt(3) h^2 / 12 [A2, A1] at the Gauss points, x_{n+1} = exp(Omega) x_n
// (Iserles & Norsett 1999, Phil. Trans. R. Soc. A 357; Blanes, Casas & Ros 2000, BIT 40): exact for constant A,
// so the step follows the time variation of A(t), not the highest mode. rk4: classical RK4 (Kutta 1901),
// whose step is set by the highest eigenvalue of A.
enum class FloquetIntegrator { magnus4, rk4 };

struct FloquetOptions {
    FloquetIntegrator integrator = FloquetIntegrator::magnus4;
    // Steps over the integrated interval (T, or T/N with the blade symmetry). 0: start from min_steps
    // (RK4: the smallest count with h max|eig A(0)| <= 0.5, at least min_steps) and double it until no Floquet
    // exponent changes by more than `tolerance` relative to its magnitude (|d eta| / |eta|, |eta| estimated
    // by |A(0) v| of its unit eigenvector, at least 2 pi / T) between h and h/2.
    int steps = 0;
    int min_steps = 32;
    int max_steps = 1 << 16;
    double tolerance = 1e-6;
    // Rows of the state used to find the dominant harmonic of an eigenvector (empty = all), e.g. the
    // displacements of a second-order system. With the blade symmetry, one blade's rows suffice (the
    // eigenvectors of S^-1 Phi(T/N) move every blade); without it, give every blade's rows (an
    // eigenvector of a repeated multiplier may leave some blades at rest).
    std::vector<int> identification_rows;
    // Weights of those rows' energies (empty = 1): states of unequal scale, e.g. a body whose coordinates carry the
    // energy of one blade, identified together with all N blades' rows (weight N).
    std::vector<double> identification_weights;
    // Skip the eigenvector re-integration and harmonic identification (principal frequencies only).
    bool identify = true;
    int threads = 0;  // OpenMP threads for the column blocks; 0 = the default
};

struct FloquetExponent {
    std::complex<double> multiplier;  // eigenvalue of Phi(T, 0) (the member of its conjugate pair with frequency >= 0)
    double decay_rate = 0.0;          // Re eta = ln|lambda| / T, 1/s (negative = stable)
    double principal_frequency = 0.0; // arg(lambda) / T in (-pi/T, pi/T], rad/s
    int harmonic = 0;                 // dominant harmonic k of p(t): frequency = principal + k 2 pi / T
    double frequency = 0.0;           // |principal + k 2 pi / T|, rad/s (rotating frame for a rotor blade)
    double frequency_hz = 0.0;
    double damping_ratio = 0.0;       // -Re eta / |eta|
    double dominant_fraction = 1.0;   // energy of the dominant harmonic / total of p(t)
    Eigen::VectorXcd eigenvector;     // x(0) of the eigensolution (unit norm)
};

struct FloquetResult {
    Eigen::MatrixXd monodromy;  // Phi(T, 0)
    std::vector<FloquetExponent> exponents;  // one per complex-conjugate pair (Im lambda >= 0), by frequency
    int steps = 0;              // integrator steps over the integrated interval
    double step_change = 0.0;   // largest relative exponent change at the last halving (0: fixed steps)
    double integrated_interval = 0.0;  // T or T/N
};

// Full period T.
FloquetResult floquetAnalysis(const PeriodicSystemFn& A, int n, double period, const FloquetOptions& options = {});

// N-fold blade symmetry: A(t + T/N) = S A(t) S^-1 with the permutation (S x)[i] = x[shift[i]] (S^N = I).
// Integrates [0, T/N] only. Same result as floquetAnalysis up to the integration error.
FloquetResult floquetAnalysisCyclic(const PeriodicSystemFn& A, int n, double period, int blades,
                                    const std::vector<int>& shift, const FloquetOptions& options = {});

// N identical blades not coupled to each other, blade b obeying x_b' = A(t + b T/N) x_b (A of period T, the
// blade's own system, `blade_states` states): the rotor's map over T/N is Q = S^-1 diag(Phi(b T/N + T/N, b T/N)),
// one blade's transition matrices over the N 1/N-revolution segments (integrated in parallel: A must then be
// safe to call from several threads). The rotor's exponents come from Q: one per multiblade coordinate,
// N copies of each blade exponent. Identification rows are the blade's.
FloquetResult floquetAnalysisIdenticalBlades(const PeriodicSystemFn& A, int blade_states, double period, int blades,
                                             const FloquetOptions& options = {});

// The blade shift of a rotor state made of `blades` consecutive blocks of `block` states each
// (block b holds blade b): blade b at t + T/N is where blade b + 1 was at t.
std::vector<int> bladeShiftPermutation(int blades, int block);

// Periodic interpolation of a matrix sampled at M equally spaced times over one period (trigonometric
// interpolation: exact at the samples, smooth in between, as the RK4 stages need).
class PeriodicMatrixInterpolant {
public:
    PeriodicMatrixInterpolant(const std::vector<Eigen::MatrixXd>& samples, double period);
    void evaluate(double t, Eigen::MatrixXd& A) const;
    void derivative(double t, Eigen::MatrixXd& dA) const;  // d A / dt of the same trigonometric interpolant
    int rows() const { return rows_; }

private:
    double period_;
    int rows_ = 0, cols_ = 0, samples_ = 0;
    std::vector<Eigen::MatrixXd> cosine_, sine_;  // harmonic k = 0..K
};

}  // namespace rotor3d
