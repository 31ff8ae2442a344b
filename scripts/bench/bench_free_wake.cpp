// Wall and CPU time of a relaxed free wake (issue 5 target: 6 turns, coaxial 2 x 2 blades, 5 deg
// azimuth, under 60 s on 2 cores). An Ingenuity-like coaxial rotor (R = 0.605 m, 2537 rpm, spacing
// 0.17 R, seed 002) in hover at C_T/sigma ~ 0.1 with a fixed bound circulation (the wake alone) or,
// with --coupled, the rigid-blade lifting line iterated with it (solveRigidFreeWake).
// Usage: bench_free_wake [--coupled] [--turns 6] [--step 5] [--far 2] [--pc] [--mu 0] [--single] [--march N]
//   [--gamma-relax 0.5] [--core 0.1] [--iterations 300] [--freeze N] [--settle N] [--1rev A] [--linear] [--ct-sigma 0.1]
//   --mu: advance ratio (shaft not tilted); --single: the upper rotor alone; --march N: time marching instead of
//   the relaxation (fixed circulation: N revolutions; --coupled: one revolution per circulation update);
//   --gamma-relax: circulation under-relaxation; --core: r_c0 / c; --iterations: coupled iterations;
//   --freeze N: after the coupled solve, N more wake iterations with its circulation frozen; --1rev A: the fixed
//   circulation times (1 + A sin psi); --settle N: N wake iterations under the start's circulation before coupling. ROTOR3D_TRACE_WAKE=1 prints the coupled iterations' changes.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numbers>
#include <string>

#include "rotor3d/aero/free_wake.hpp"

using namespace rotor3d::aero;
using std::numbers::pi;

namespace {
double cpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}
}  // namespace

int main(int argc, char** argv) {
    bool coupled = false, pc = false, single = false, linear = false;
    double turns = 6, step = 5, far = 2, mu = 0, gamma_relaxation = 0.5, core = 0.1, one_per_rev = 0.0, loading = 0.1;
    int march = 0, iterations_max = 300, freeze = 0, settle = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--coupled") coupled = true;
        else if (a == "--pc") pc = true;
        else if (a == "--turns" && i + 1 < argc) turns = std::stod(argv[++i]);
        else if (a == "--step" && i + 1 < argc) step = std::stod(argv[++i]);
        else if (a == "--far" && i + 1 < argc) far = std::stod(argv[++i]);
        else if (a == "--mu" && i + 1 < argc) mu = std::stod(argv[++i]);
        else if (a == "--march" && i + 1 < argc) march = std::stoi(argv[++i]);
        else if (a == "--single") single = true;
        else if (a == "--linear") linear = true;
        else if (a == "--ct-sigma" && i + 1 < argc) loading = std::stod(argv[++i]);
        else if (a == "--gamma-relax" && i + 1 < argc) gamma_relaxation = std::stod(argv[++i]);
        else if (a == "--core" && i + 1 < argc) core = std::stod(argv[++i]);
        else if (a == "--1rev" && i + 1 < argc) one_per_rev = std::stod(argv[++i]);
        else if (a == "--iterations" && i + 1 < argc) iterations_max = std::stoi(argv[++i]);
        else if (a == "--freeze" && i + 1 < argc) freeze = std::stoi(argv[++i]);
        else if (a == "--settle" && i + 1 < argc) settle = std::stoi(argv[++i]);
    }
    const double R = 0.605, omega = 2537 * 2 * pi / 60, chord = 0.1 * R, root = 0.1 * R;
    const int panels = 20;
    std::vector<double> edges;
    for (int i = 0; i <= panels; ++i) edges.push_back(root + (R - root) * std::sin(0.5 * pi * i / panels));
    FreeWakeRotor upper;
    upper.blade_count = 2, upper.radius = R, upper.rotational_speed = omega, upper.panel_edges = edges, upper.tip_chord = chord;
    FreeWakeRotor lower = upper;
    lower.clockwise = true;
    lower.hub_position = {0, 0, -0.17 * R};
    FreeWakeSettings settings;
    settings.azimuth_step_deg = step, settings.turns = turns, settings.far_wake_turns = far, settings.predictor_corrector = pc;
    settings.initial_core_radius_over_chord = core;
    if (march > 0) settings.solution = WakeSolution::time_marching;
    FreeWakeFlight flight;
    flight.density = 0.0175, flight.dynamic_viscosity = 1.1e-5;  // Mars chamber (seed 002)
    flight.freestream = freestreamVelocity(omega * R, mu, 0.0);
    const int rotor_count = single ? 1 : 2;
    std::vector<FreeWakeRotor> rotors{upper};
    if (!single) rotors.push_back(lower);
    FreeWake wake(rotors, flight, settings);
    const double wall0 = omp_get_wtime(), cpu0 = cpuSeconds();
    int iterations = 0;
    bool converged = false;
    double change = 0;
    if (coupled) {
        FreeWakeBlade blade;
        for (int j = 0; j < panels; ++j) {
            const double r = 0.5 * (edges[j] + edges[j + 1]) / R;
            blade.chord.push_back(chord);
            blade.twist.push_back(-10 * pi / 180 * (r - 0.75));
        }
        blade.polar = [](double alpha, double, double) { return LiftDrag{5.7 * alpha, 0.02}; };
        RigidFreeWakeOptions options;
        options.speed_of_sound = 269;
        options.circulation_relaxation = gamma_relaxation;
        options.max_iterations = iterations_max;
        const PitchControls controls{12 * pi / 180, 0, 0};
        if (settle > 0) {  // --settle N: the start's circulation (one coupled update), then N wake iterations frozen
            RigidFreeWakeOptions first = options;
            first.max_iterations = 1, first.min_iterations = 1;
            solveRigidFreeWake(wake, std::vector<FreeWakeBlade>(rotor_count, blade), std::vector<PitchControls>(rotor_count, controls), first);
            for (int rev = 0; rev < settle; ++rev) change = wake.iterate();
            std::printf("  settled %d wake iterations under the start's circulation: change %.3e R\n", settle, change);
            if (std::getenv("BENCH_PRINT_TIP")) {
                for (int k = 0; k < wake.azimuthSteps(); ++k) std::printf("%.3g ", wake.tipVortexStrength(0, 0, k));
                std::printf("\n");
            }
        }
        const auto result = solveRigidFreeWake(wake, std::vector<FreeWakeBlade>(rotor_count, blade),
                                               std::vector<PitchControls>(rotor_count, controls), options);
        iterations = result.iterations, converged = result.converged, change = result.wake_change;
        std::printf("upper C_T/sigma %.4f, lower %.4f, FM upper %.3f\n", result.rotors[0].blade_loading,
                    single ? 0.0 : result.rotors[1].blade_loading, result.rotors[0].figure_of_merit);
        if (std::getenv("BENCH_PRINT_TIP")) {
            for (int k = 0; k < wake.azimuthSteps(); ++k) std::printf("%.3g ", wake.tipVortexStrength(0, 0, k));
            std::printf("\n");
        }
        for (int rev = 0; rev < freeze; ++rev)  // the last circulation frozen: does the wake itself settle?
            std::printf("  frozen circulation, revolution %d: change %.3e R\n", rev + 1, wake.iterate());
    } else {
        // Bound circulation of an ideally twisted blade (Gamma constant) at C_T/sigma ~ 0.1 per rotor.
        const double sigma = 2 * chord * (R - root) / (pi * R * R);
        const double ct = loading * sigma;
        // Kutta-Joukowski: T = N_b rho Omega Gamma (R^2 - r_root^2) / 2 = C_T rho pi R^2 (Omega R)^2.
        const double gamma = ct * pi * R * R * (omega * R) * (omega * R) / (2 * omega * 0.5 * (R * R - root * root));
        std::vector<RotorCirculationHistory> history(rotor_count, RotorCirculationHistory(2));
        for (auto& rotor : history)
            for (std::size_t b = 0; b < rotor.size(); ++b) {
                rotor[b].circulation.assign(wake.azimuthSteps(), std::vector<double>(panels, gamma));
                for (int k = 0; k < wake.azimuthSteps(); ++k) {  // --1rev: Gamma (1 + A sin psi_blade)
                    const double psi = 2 * pi * (double(k) / wake.azimuthSteps() + double(b) / rotor.size());
                    for (int j = 0; j < panels; ++j)  // --linear: Gamma proportional to r (same thrust: x 1.5 at the tip)
                        rotor[b].circulation[k][j] *= (1 + one_per_rev * std::sin(psi)) *
                                                      (linear ? 0.5 * (edges[j] + edges[j + 1]) / R * 1.5 : 1.0);
                }
            }
        wake.setCirculation(history);
        wake.initializeGeometry();
        if (march > 0) {
            for (int rev = 0; rev < march; ++rev) {
                change = wake.marchRevolution();
                std::printf("  revolution %d: change %.3e R\n", rev + 1, change);
            }
            iterations = march, converged = change < settings.tolerance;
        } else {
            const FreeWakeReport report = wake.relax();
            iterations = report.iterations, converged = report.converged, change = report.change;
        }
    }
    const double wall = omp_get_wtime() - wall0, cpu = cpuSeconds() - cpu0;
    const FreeWakeReport& s = wake.statistics();
    std::printf("free wake %s, mu %g, %g + %g turns, %g deg, %s%s: %d iterations (converged %d, change %.2e), "
                "%d evaluations, %.3g interactions; wall %.2f s, CPU %.2f s, %d threads, %.3g interactions/s (wall)\n",
                single ? "single 2-bladed" : "coaxial 2x2", mu, turns, far, step, coupled ? "coupled lifting line" : "fixed circulation", pc ? ", predictor-corrector" : "",
                iterations, converged, change, s.velocity_evaluations, s.interactions, wall, cpu, omp_get_max_threads(),
                s.interactions / wall);
    return converged ? 0 : 1;
}
