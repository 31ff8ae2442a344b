// Floquet transition matrix by Magnus or RK4, characteristic exponents and their mode identification.
#include "rotor3d/solver/floquet.hpp"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <set>
#include <unsupported/Eigen/FFT>

#include "rotor3d/core/error.hpp"
#include "rotor3d/solver/floquet_magnus.hpp"

namespace rotor3d {
namespace {

// Samples of selected rows of X(t) at every `stride`-th step (step 0 included), column-major per sample.
struct RowSampler {
    std::vector<int> rows;
    int stride = 1;
    std::vector<Eigen::MatrixXd> samples;  // rows.size() x cols, one per stored step
    void take(const Eigen::MatrixXd& X) {
        Eigen::MatrixXd s(rows.size(), X.cols());
        for (std::size_t r = 0; r < rows.size(); ++r) s.row(r) = X.row(rows[r]);
        samples.push_back(std::move(s));
    }
};

// X' = A(t) X over [0, steps h] by classical RK4 (Kutta 1901). A is evaluated once per stage time (two new
// times per step) on one thread; the columns are split in blocks over the threads, each block's
// stages being independent products (the columns of a transition matrix are independent solutions).
void integrate(const PeriodicSystemFn& A_of_t, double h, int steps, Eigen::MatrixXd& X, int threads, RowSampler* sampler) {
    const Eigen::Index n = X.rows(), cols = X.cols();
    Eigen::MatrixXd A0(n, n), Ahalf(n, n), A1(n, n);
    A_of_t(0.0, A0);
    // Threads only where a step's work (about 4 n^2 cols flops) dwarfs the fork cost.
    const int team = (static_cast<double>(n) * n * cols > 2e5) ? std::max(1, threads > 0 ? threads : omp_get_max_threads()) : 1;
    const int blocks = static_cast<int>(std::min<Eigen::Index>(team, cols));
    std::vector<Eigen::Index> start(blocks + 1);
    for (int b = 0; b <= blocks; ++b) start[b] = cols * b / blocks;
    if (sampler && sampler->stride > 0) sampler->take(X);
    for (int step = 0; step < steps; ++step) {
        const double t = step * h;
        A_of_t(t + 0.5 * h, Ahalf);
        A_of_t(t + h, A1);
#pragma omp parallel for num_threads(blocks) schedule(static, 1) if (blocks > 1)
        for (int b = 0; b < blocks; ++b) {
            const Eigen::Index c0 = start[b], w = start[b + 1] - start[b];
            if (w == 0) continue;
            auto Xb = X.middleCols(c0, w);
            const Eigen::MatrixXd k1 = A0 * Xb;
            const Eigen::MatrixXd k2 = Ahalf * (Xb + 0.5 * h * k1);
            const Eigen::MatrixXd k3 = Ahalf * (Xb + 0.5 * h * k2);
            const Eigen::MatrixXd k4 = A1 * (Xb + h * k3);
            Xb += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        std::swap(A0, A1);
        if (sampler && (step + 1) % sampler->stride == 0 && step + 1 < steps) sampler->take(X);
    }
}

// Largest |eigenvalue| of A(0): the step-size scale of the integration.
double spectralRadius(const PeriodicSystemFn& A_of_t, int n) {
    Eigen::MatrixXd A(n, n);
    A_of_t(0.0, A);
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    return es.eigenvalues().cwiseAbs().maxCoeff();
}

// Largest relative change of a Floquet exponent between two transition-matrix estimates:
// |d eta| / |eta| = |d mu| / |mu| / (interval |eta|), with |eta| estimated by |A(0) v| for the unit
// eigenvector v (x'(0) = A(0) x(0) = eta v + p'(0): within the harmonic content of the mode), at least the
// fundamental 2 pi / T. Relative, because the RK4 error of a mode grows like (omega h)^4 omega: an absolute
// bound would be set by the highest mode of the basis, which matters least.
double exponentChange(const Eigen::VectorXcd& coarse, const Eigen::EigenSolver<Eigen::MatrixXd>& fine, const Eigen::MatrixXd& A0,
                      double interval, double period) {
    const Eigen::VectorXcd& mu = fine.eigenvalues();
    const double largest = mu.cwiseAbs().maxCoeff();
    double change = 0.0;
    for (Eigen::Index i = 0; i < mu.size(); ++i) {
        if (std::abs(mu[i]) < 1e-6 * largest) continue;  // decayed to nothing over the interval
        double nearest = 1e300;
        for (Eigen::Index j = 0; j < coarse.size(); ++j) nearest = std::min(nearest, std::abs(coarse[j] - mu[i]));
        const Eigen::VectorXcd v = fine.eigenvectors().col(i).normalized();
        const double scale = std::max((A0.cast<std::complex<double>>() * v).norm(), 2.0 * M_PI / period);
        change = std::max(change, nearest / std::abs(mu[i]) / (interval * scale));
    }
    return change;
}

struct Transition {
    Eigen::MatrixXd matrix;
    int steps = 0;
    double change = 0.0;
};

// The one-interval map (Phi(interval, 0), or S^-1 Phi for the blade symmetry) computed by `run(steps)`,
// with the step-halving check on its eigenvalues.
Transition convergedMap(const std::function<Eigen::MatrixXd(int)>& run, const Eigen::MatrixXd& A0, double interval, double period,
                        const FloquetOptions& o) {
    Transition tr;
    if (o.steps > 0) {
        tr.steps = o.steps;
        tr.matrix = run(o.steps);
        return tr;
    }
    // RK4: h rho <= 0.5 keeps every mode well inside its stability region (|h lambda| < 2.8). Magnus is exact
    // for constant A: min_steps.
    int steps = o.min_steps;
    if (o.integrator == FloquetIntegrator::rk4) {
        const double rho = Eigen::EigenSolver<Eigen::MatrixXd>(A0, false).eigenvalues().cwiseAbs().maxCoeff();
        steps = std::max(o.min_steps, static_cast<int>(std::ceil(rho * interval / 0.5)));
    }
    Eigen::MatrixXd coarse = run(steps);
    Eigen::VectorXcd coarse_eig = Eigen::EigenSolver<Eigen::MatrixXd>(coarse, false).eigenvalues();
    while (true) {
        if (2 * steps > o.max_steps)
            throw AnalysisError("Floquet analysis: the exponents did not converge to " + std::to_string(o.tolerance) + " within " +
                                std::to_string(o.max_steps) + " steps (relative change " + std::to_string(tr.change) + ")");
        Eigen::MatrixXd fine = run(2 * steps);
        const Eigen::EigenSolver<Eigen::MatrixXd> fine_es(fine, true);
        tr.change = exponentChange(coarse_eig, fine_es, A0, interval, period);
        steps *= 2;
        coarse = std::move(fine);
        coarse_eig = fine_es.eigenvalues();
        if (tr.change < o.tolerance) break;
    }
    tr.matrix = std::move(coarse);
    tr.steps = steps;
    return tr;
}

// One integration of X' = A(t) X over [0, steps h] by the chosen integrator (the Magnus exponentials of the last run are
// kept in `magnus` for the sampling pass); samples of `rows` at `wanted` equally spaced times (or more) if rows is not empty.
struct Integration {
    const PeriodicSystemFn& A_of_t;
    FloquetIntegrator integrator;
    int threads;
    Eigen::VectorXd balance;  // Magnus: the diagonal similarity of the exponentials
    MagnusSteps magnus;
    void run(double h, int steps, Eigen::MatrixXd& X, const std::vector<int>& rows, int wanted, std::vector<Eigen::MatrixXd>* samples,
             bool store) {
        if (integrator == FloquetIntegrator::rk4) {
            RowSampler sampler;
            if (samples) {
                sampler.rows = rows;
                sampler.stride = std::max(1, steps / wanted);
            }
            integrate(A_of_t, h, steps, X, threads, samples ? &sampler : nullptr);
            if (samples) *samples = std::move(sampler.samples);
            return;
        }
        MagnusSampler sampler;
        if (samples) {
            sampler.rows = rows;
            magnusSamplingLayout(steps, wanted, sampler.stride, sampler.substeps);
        }
        magnusIntegrate(A_of_t, balance, 0.0, h, steps, X, threads, magnus, store, samples ? &sampler : nullptr);
        if (samples) *samples = std::move(sampler.samples);
    }
};

Transition transitionMatrix(Integration& integration, int n, double interval, double period, const FloquetOptions& o,
                            const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>& reduce) {
    Eigen::MatrixXd A0(n, n);
    integration.A_of_t(0.0, A0);
    if (o.integrator == FloquetIntegrator::magnus4) integration.balance = balancingScale(A0);
    auto run = [&](int steps) {
        Eigen::MatrixXd X = Eigen::MatrixXd::Identity(n, n);
        integration.run(interval / steps, steps, X, {}, 0, nullptr, true);
        return reduce(X);
    };
    return convergedMap(run, A0, interval, period, o);
}

// Full-period series of the identification rows from samples of the N segments: x(t + k T/N) = mu^k S^k x(t)
// for an eigenvector of Q; segment_rows(k, s) gives, for sample s of segment k, the wanted rows of S^k x(t_s)
// (rows x columns, real and imaginary parts of each complex eigenvector in adjacent columns).
std::vector<Eigen::MatrixXd> cyclicSeries(int blades, int per_segment, const std::vector<std::complex<double>>& mu_of_column,
                                          const std::function<Eigen::MatrixXd(int, int)>& segment_rows) {
    std::vector<Eigen::MatrixXd> full;
    for (int k = 0; k < blades; ++k)
        for (int j = 0; j < per_segment; ++j) {
            Eigen::MatrixXd out = segment_rows(k, j);
            const Eigen::Index cols = out.cols();
            for (Eigen::Index c = 0; c < cols;) {
                const std::complex<double> factor = std::pow(mu_of_column[c], k);
                const bool pair = c + 1 < cols && mu_of_column[c].imag() > 0.0 && mu_of_column[c + 1] == mu_of_column[c];
                if (pair) {
                    const Eigen::VectorXd re = out.col(c), im = out.col(c + 1);
                    out.col(c) = factor.real() * re - factor.imag() * im;
                    out.col(c + 1) = factor.imag() * re + factor.real() * im;
                    c += 2;
                } else {
                    out.col(c) *= factor.real();
                    c += 1;
                }
            }
            full.push_back(std::move(out));
        }
    return full;
}

// Exponents of the multipliers mu of `reduced` (the map over `interval`; lambda = mu^(period/interval)),
// the dominant harmonic of each eigenvector's periodic part found from `periodic_samples`
// (given the initial conditions, returns x(t_j) at M equally spaced times over the full period for the
// selected rows, one matrix rows x columns per time).
FloquetResult exponents(const Eigen::MatrixXd& reduced, double interval, double period, const FloquetOptions& o,
                        const std::function<std::vector<Eigen::MatrixXd>(const Eigen::MatrixXd&, const std::vector<std::complex<double>>&)>&
                            periodic_samples) {
    FloquetResult result;
    Eigen::EigenSolver<Eigen::MatrixXd> es(reduced, o.identify);
    const Eigen::Index n = reduced.rows();
    const double fundamental = 2.0 * M_PI / period;
    // One of each conjugate pair.
    std::vector<Eigen::Index> picked;
    for (Eigen::Index i = 0; i < n; ++i) {
        const auto mu = es.eigenvalues()[i];
        if (mu.imag() < 0.0) continue;
        if (mu.imag() == 0.0 || mu.imag() > 0.0) picked.push_back(i);
    }
    std::vector<std::complex<double>> eta0(picked.size());
    for (std::size_t p = 0; p < picked.size(); ++p) eta0[p] = std::log(es.eigenvalues()[picked[p]]) / interval;
    std::vector<Eigen::MatrixXd> samples;
    Eigen::MatrixXd X0;
    std::vector<int> column_re(picked.size()), column_im(picked.size(), -1);
    if (o.identify) {
        int cols = 0;
        for (std::size_t p = 0; p < picked.size(); ++p) cols += (es.eigenvalues()[picked[p]].imag() > 0.0) ? 2 : 1;
        X0.resize(n, cols);
        int c = 0;
        for (std::size_t p = 0; p < picked.size(); ++p) {
            const Eigen::VectorXcd v = es.eigenvectors().col(picked[p]).normalized();
            column_re[p] = c;
            X0.col(c++) = v.real();
            if (es.eigenvalues()[picked[p]].imag() > 0.0) {
                column_im[p] = c;
                X0.col(c++) = v.imag();
            }
        }
        std::vector<std::complex<double>> mu_of_column(cols);
        for (std::size_t p = 0; p < picked.size(); ++p) {
            mu_of_column[column_re[p]] = es.eigenvalues()[picked[p]];
            if (column_im[p] >= 0) mu_of_column[column_im[p]] = es.eigenvalues()[picked[p]];
        }
        samples = periodic_samples(X0, mu_of_column);
    }
    Eigen::FFT<double> fft;
    for (std::size_t p = 0; p < picked.size(); ++p) {
        FloquetExponent e;
        const auto mu = es.eigenvalues()[picked[p]];
        e.multiplier = std::pow(mu, period / interval);
        e.decay_rate = eta0[p].real();
        e.principal_frequency = std::arg(e.multiplier) / period;
        // The principal frequency of lambda, not of mu: eta0 = ln(mu) / interval may differ from it by a
        // multiple of the fundamental; the harmonic below is counted from arg(lambda) / T.
        const double shift_from_mu = eta0[p].imag() - e.principal_frequency;
        if (o.identify) {
            e.eigenvector = es.eigenvectors().col(picked[p]).normalized();
            const int M = static_cast<int>(samples.size());
            const int rows = static_cast<int>(samples.front().rows());
            Eigen::VectorXd energy = Eigen::VectorXd::Zero(M);
            std::vector<std::complex<double>> series(M), spectrum;
            for (int r = 0; r < rows; ++r) {
                for (int j = 0; j < M; ++j) {
                    const double t = period * j / M;
                    const std::complex<double> x(samples[j](r, column_re[p]), column_im[p] >= 0 ? samples[j](r, column_im[p]) : 0.0);
                    series[j] = x * std::exp(-eta0[p] * t);  // periodic part over T
                }
                fft.fwd(spectrum, series);
                const double weight = r < static_cast<int>(o.identification_weights.size()) ? o.identification_weights[r] : 1.0;
                for (int j = 0; j < M; ++j) energy[j] += weight * std::norm(spectrum[j]);
            }
            int best = 0;
            energy.maxCoeff(&best);
            const int k_of_eta0 = best < (M + 1) / 2 ? best : best - M;
            const double total = energy.sum();
            e.dominant_fraction = total > 0 ? energy[best] / total : 1.0;
            const double shift = shift_from_mu + k_of_eta0 * fundamental;
            e.harmonic = static_cast<int>(std::lround(shift / fundamental));
        }
        // Report the member of the conjugate pair with the positive identified frequency.
        if (e.principal_frequency + e.harmonic * fundamental < 0.0) {
            e.multiplier = std::conj(e.multiplier);
            e.principal_frequency = -e.principal_frequency;
            e.harmonic = -e.harmonic;
            e.eigenvector = e.eigenvector.conjugate();
        }
        e.frequency = std::abs(e.principal_frequency + e.harmonic * fundamental);
        e.frequency_hz = e.frequency / (2.0 * M_PI);
        const double modulus = std::hypot(e.decay_rate, e.frequency);
        e.damping_ratio = modulus > 0 ? -e.decay_rate / modulus : 0.0;
        result.exponents.push_back(std::move(e));
    }
    std::sort(result.exponents.begin(), result.exponents.end(),
              [](const FloquetExponent& a, const FloquetExponent& b) { return a.frequency < b.frequency; });
    return result;
}

// Samples per period for the harmonic identification: four per cycle of the fastest mode, at least 64.
int identificationSamples(double spectral_radius, double period) {
    const int highest = static_cast<int>(std::ceil(spectral_radius * period / (2.0 * M_PI))) + 2;
    return std::max(64, 4 * highest);
}

std::vector<int> identificationRows(int n, const FloquetOptions& o) {
    if (o.identification_rows.empty()) {
        std::vector<int> rows(n);
        for (int i = 0; i < n; ++i) rows[i] = i;
        return rows;
    }
    for (int r : o.identification_rows)
        if (r < 0 || r >= n) throw InputError("Floquet analysis: identification row " + std::to_string(r) + " is outside the state");
    if (!o.identification_weights.empty() && o.identification_weights.size() != o.identification_rows.size())
        throw InputError("Floquet analysis: one identification weight per identification row is required");
    return o.identification_rows;
}

void checkInput(int n, double period, const FloquetOptions& o) {
    if (n <= 0) throw InputError("Floquet analysis: the state size must be positive");
    if (!(period > 0.0) || !std::isfinite(period)) throw InputError("Floquet analysis: the period must be positive and finite");
    if (o.steps < 0 || o.min_steps < 1 || o.max_steps < o.min_steps || !(o.tolerance > 0.0))
        throw InputError("Floquet analysis: steps >= 0, min_steps >= 1, max_steps >= min_steps and tolerance > 0 are required");
}

}  // namespace

FloquetResult floquetAnalysis(const PeriodicSystemFn& A_of_t, int n, double period, const FloquetOptions& o) {
    checkInput(n, period, o);
    Integration integration{A_of_t, o.integrator, o.threads, {}, {}};
    const Transition tr = transitionMatrix(integration, n, period, period, o, [](const Eigen::MatrixXd& X) { return X; });
    auto samples = [&](const Eigen::MatrixXd& X0, const std::vector<std::complex<double>>&) {
        const int wanted = identificationSamples(spectralRadius(A_of_t, n), period);
        // RK4 steps: a multiple of the sample count at least as fine as the converged transition matrix;
        // Magnus: the converged run's exponentials, sampled inside the steps if they are fewer than the samples.
        const int steps = o.integrator == FloquetIntegrator::rk4 ? std::max(1, (tr.steps + wanted - 1) / wanted) * wanted : tr.steps;
        std::vector<Eigen::MatrixXd> taken;
        Eigen::MatrixXd X = X0;
        integration.run(period / steps, steps, X, identificationRows(n, o), wanted, &taken, false);
        return taken;
    };
    FloquetResult result = exponents(tr.matrix, period, period, o, samples);
    result.monodromy = tr.matrix;
    result.steps = tr.steps;
    result.step_change = tr.change;
    result.integrated_interval = period;
    return result;
}

FloquetResult floquetAnalysisCyclic(const PeriodicSystemFn& A_of_t, int n, double period, int blades, const std::vector<int>& shift,
                                    const FloquetOptions& o) {
    checkInput(n, period, o);
    if (blades < 1) throw InputError("Floquet analysis: the blade count must be at least 1");
    if (static_cast<int>(shift.size()) != n) throw InputError("Floquet analysis: the blade shift must have one entry per state");
    {
        std::vector<int> sorted = shift;
        std::sort(sorted.begin(), sorted.end());
        for (int i = 0; i < n; ++i)
            if (sorted[i] != i) throw InputError("Floquet analysis: the blade shift must be a permutation of the states");
    }
    const double interval = period / blades;
    // (S x)[i] = x[shift[i]]  =>  (S^-1 X)[shift[i], :] = X[i, :].
    auto inverse_shift = [&](const Eigen::MatrixXd& X) {
        Eigen::MatrixXd Y(X.rows(), X.cols());
        for (int i = 0; i < n; ++i) Y.row(shift[i]) = X.row(i);
        return Y;
    };
    // Phi(t + T/N, T/N) = S Phi(t, 0) S^-1 => Phi(T/N) = S Q with Q = S^-1 Phi(T/N), Phi(T) = S^N Q^N = Q^N.
    Integration integration{A_of_t, o.integrator, o.threads, {}, {}};
    const Transition tr = transitionMatrix(integration, n, interval, period, o, inverse_shift);
    const Eigen::MatrixXd& Q = tr.matrix;
    auto samples = [&](const Eigen::MatrixXd& X0, const std::vector<std::complex<double>>& mu_of_column) {
        const int wanted_per_segment = (identificationSamples(spectralRadius(A_of_t, n), period) + blades - 1) / blades;
        // Rows needed: the identification rows and their images under every power of the shift.
        const std::vector<int> wanted_rows = identificationRows(n, o);
        std::set<int> needed(wanted_rows.begin(), wanted_rows.end());
        std::vector<int> power(n);
        for (int i = 0; i < n; ++i) power[i] = i;
        for (int k = 1; k < blades; ++k) {
            for (int i = 0; i < n; ++i) power[i] = shift[power[i]];  // (S^k x)[i] = x[power[i]]
            for (int r : wanted_rows) needed.insert(power[r]);
        }
        const std::vector<int> sampled_rows(needed.begin(), needed.end());
        // RK4 steps: a multiple of the sample count at least as fine as the converged transition matrix;
        // Magnus: the converged run's exponentials, sampled inside the steps if they are fewer than the samples.
        const int steps = o.integrator == FloquetIntegrator::rk4
                              ? std::max(1, (tr.steps + wanted_per_segment - 1) / wanted_per_segment) * wanted_per_segment
                              : tr.steps;
        std::vector<Eigen::MatrixXd> taken;
        Eigen::MatrixXd X = X0;
        integration.run(interval / steps, steps, X, sampled_rows, wanted_per_segment, &taken, false);
        const int per_segment = static_cast<int>(taken.size());
        std::vector<int> position(n, -1);
        for (std::size_t r = 0; r < sampled_rows.size(); ++r) position[sampled_rows[r]] = static_cast<int>(r);
        // x(t + k T/N) = mu^k S^k x(t) for an eigenvector of Q: the full period from the first segment.
        std::vector<std::vector<int>> powers(blades, std::vector<int>(n));
        for (int i = 0; i < n; ++i) powers[0][i] = i;
        for (int k = 1; k < blades; ++k)
            for (int i = 0; i < n; ++i) powers[k][i] = shift[powers[k - 1][i]];
        auto full = cyclicSeries(blades, per_segment, mu_of_column, [&](int k, int j) {
            const Eigen::MatrixXd& s = taken[j];
            Eigen::MatrixXd out(wanted_rows.size(), s.cols());
            for (std::size_t r = 0; r < wanted_rows.size(); ++r) out.row(r) = s.row(position[powers[k][wanted_rows[r]]]);
            return out;
        });
        return full;
    };
    FloquetResult result = exponents(Q, interval, period, o, samples);
    Eigen::MatrixXd monodromy = Eigen::MatrixXd::Identity(n, n);
    for (int k = 0; k < blades; ++k) monodromy = Q * monodromy;
    result.monodromy = std::move(monodromy);
    result.steps = tr.steps;
    result.step_change = tr.change;
    result.integrated_interval = interval;
    return result;
}

FloquetResult floquetAnalysisIdenticalBlades(const PeriodicSystemFn& A_of_t, int nb, double period, int blades, const FloquetOptions& o) {
    checkInput(nb, period, o);
    if (blades < 1) throw InputError("Floquet analysis: the blade count must be at least 1");
    const int n = nb * blades;
    const double interval = period / blades;
    Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(n, n), Ab(nb, nb);
    for (int b = 0; b < blades; ++b) {
        A_of_t(b * interval, Ab);
        A0.block(b * nb, b * nb, nb, nb) = Ab;
    }
    const int team = std::max(1, o.threads > 0 ? o.threads : omp_get_max_threads());
    const double rho = Eigen::EigenSolver<Eigen::MatrixXd>(A0, false).eigenvalues().cwiseAbs().maxCoeff();
    const int per_segment = (identificationSamples(rho, period) + blades - 1) / blades;
    const std::vector<int> rows = identificationRows(nb, o);
    // Each segment's transition matrix is sampled (identification rows) as it is integrated: the eigensolutions
    // over the segment are then x_k(t) = Phi_k(t) v_k, with no re-integration. RK4 step counts are multiples of
    // the samples per segment (equally spaced samples); Magnus samples inside its steps when they are fewer.
    const bool magnus = o.integrator == FloquetIntegrator::magnus4;
    Eigen::MatrixXd A_first(nb, nb);
    A_of_t(0.0, A_first);
    const Eigen::VectorXd balance = magnus ? balancingScale(A_first) : Eigen::VectorXd();
    std::vector<std::vector<Eigen::MatrixXd>> taken(blades);
    auto run = [&](int steps) {
        Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
#pragma omp parallel for num_threads(std::min(team, blades)) schedule(dynamic, 1)
        for (int b = 0; b < blades; ++b) {
            Eigen::MatrixXd X = Eigen::MatrixXd::Identity(nb, nb);
            const double t0 = b * interval;
            const PeriodicSystemFn segment = [&](double t, Eigen::MatrixXd& A) { A_of_t(t0 + t, A); };
            if (magnus) {
                MagnusSteps unused;
                MagnusSampler sampler;
                sampler.rows = rows;
                magnusSamplingLayout(steps, per_segment, sampler.stride, sampler.substeps);
                magnusIntegrate(segment, balance, 0.0, interval / steps, steps, X, 1, unused, false, &sampler);
                taken[b] = std::move(sampler.samples);
            } else {
                RowSampler sampler;
                sampler.rows = rows;
                sampler.stride = std::max(1, steps / per_segment);
                integrate(segment, interval / steps, steps, X, 1, &sampler);
                taken[b] = std::move(sampler.samples);
            }
            // Q: block (b + 1, b) = Phi(b T/N + T/N, b T/N) (S^-1 moves blade b's rows to blade b + 1).
            Q.block(((b + 1) % blades) * nb, b * nb, nb, nb) = X;
        }
        return Q;
    };
    FloquetOptions oo = o;
    if (!magnus) {
        if (oo.steps > 0) oo.steps = per_segment * ((oo.steps + per_segment - 1) / per_segment);
        oo.min_steps =
            per_segment * ((std::max(o.min_steps, static_cast<int>(std::ceil(rho * interval / 0.5))) + per_segment - 1) / per_segment);
    }
    const Transition tr = convergedMap(run, A0, interval, period, oo);
    const Eigen::MatrixXd& Q = tr.matrix;
    auto samples = [&](const Eigen::MatrixXd& X0, const std::vector<std::complex<double>>& mu_of_column) {
        // (S^k x)[r] = x[r + k nb]: blade k's rows, x_k(t_j) = Phi_k(t_j) x_k(0).
        return cyclicSeries(blades, static_cast<int>(taken[0].size()), mu_of_column, [&](int k, int j) -> Eigen::MatrixXd {
            return taken[k][j] * X0.middleRows(static_cast<Eigen::Index>(k) * nb, nb);
        });
    };
    FloquetResult result = exponents(Q, interval, period, o, samples);
    Eigen::MatrixXd monodromy = Eigen::MatrixXd::Identity(n, n);
    for (int k = 0; k < blades; ++k) monodromy = Q * monodromy;
    result.monodromy = std::move(monodromy);
    result.steps = tr.steps;
    result.step_change = tr.change;
    result.integrated_interval = interval;
    return result;
}

std::vector<int> bladeShiftPermutation(int blades, int block) {
    // (S x) for blade b takes blade b + 1's entries.
    std::vector<int> shift(static_cast<std::size_t>(blades) * block);
    for (int b = 0; b < blades; ++b)
        for (int i = 0; i < block; ++i) shift[b * block + i] = ((b + 1) % blades) * block + i;
    return shift;
}

PeriodicMatrixInterpolant::PeriodicMatrixInterpolant(const std::vector<Eigen::MatrixXd>& samples, double period) : period_(period) {
    const int M = static_cast<int>(samples.size());
    if (M < 1) throw InputError("periodic interpolation: at least one sample is required");
    samples_ = M;
    rows_ = static_cast<int>(samples.front().rows());
    cols_ = static_cast<int>(samples.front().cols());
    const int K = M / 2;
    cosine_.assign(K + 1, Eigen::MatrixXd::Zero(rows_, cols_));
    sine_.assign(K + 1, Eigen::MatrixXd::Zero(rows_, cols_));
    for (int j = 0; j < M; ++j) {
        const double phase = 2.0 * M_PI * j / M;
        for (int k = 0; k <= K; ++k) {
            // Discrete Fourier coefficients; k = 0 and the Nyquist term (even M) carry weight 1/M.
            const double w = (k == 0 || 2 * k == M) ? 1.0 / M : 2.0 / M;
            cosine_[k] += (w * std::cos(k * phase)) * samples[j];
            if (2 * k != M && k > 0) sine_[k] += (w * std::sin(k * phase)) * samples[j];
        }
    }
}

void PeriodicMatrixInterpolant::evaluate(double t, Eigen::MatrixXd& A) const {
    const double phase = 2.0 * M_PI * t / period_;
    A = cosine_[0];
    for (std::size_t k = 1; k < cosine_.size(); ++k) {
        A += std::cos(k * phase) * cosine_[k];
        A += std::sin(k * phase) * sine_[k];
    }
}

void PeriodicMatrixInterpolant::derivative(double t, Eigen::MatrixXd& dA) const {
    const double w = 2.0 * M_PI / period_, phase = w * t;
    dA.setZero(rows_, cols_);
    for (std::size_t k = 1; k < cosine_.size(); ++k) {
        if (2 * static_cast<int>(k) == samples_) continue;  // the Nyquist term: no defined derivative
        dA -= (k * w * std::sin(k * phase)) * cosine_[k];
        dA += (k * w * std::cos(k * phase)) * sine_[k];
    }
}

}  // namespace rotor3d
