// Readers of the rotor-body and stability keys.
#include "stability_keys.hpp"

#include <cmath>

namespace rotor3d {

void readBody(const toml::table& t, const std::string& file, BodySection& b) {
    TableReader r(t, "body", file);
    b.kind = r.string("kind", std::string("fixed"), {"fixed", "gimbal"});
    const char* axis[2] = {"roll", "pitch"};
    const double common_damping = r.number("damping_ratio", 0.0, 0.0, 1.0, false, "of critical, both axes");
    for (int k = 0; k < 2; ++k) {
        const std::string a = axis[k];
        if (r.has(a + "_frequency_hz") && r.has(a + "_stiffness_nm_per_rad"))
            r.fail(r.get(a + "_frequency_hz"), a + "_frequency_hz", "give either " + a + "_frequency_hz or " + a + "_stiffness_nm_per_rad, not both");
        b.frequency_hz[k] = r.number(a + "_frequency_hz", 0.0, 0.0, INFINITY, false, "Hz, with the rotor blades as rigid masses");
        b.stiffness[k] = r.number(a + "_stiffness_nm_per_rad", 0.0, 0.0, INFINITY, false, "N m/rad");
        b.damping_ratio[k] = r.number(a + "_damping_ratio", common_damping, 0.0, 1.0, false, "of critical (default damping_ratio)");
        b.inertia_kgm2[k] = r.number(a + "_inertia_kgm2", 0.0, 0.0, INFINITY, false, "kg m^2, the body alone about the pivot");
    }
    b.pivot_height_m = r.number("pivot_height_m", 0.0, -INFINITY, INFINITY, false, "m, pivot below the hub centre");
    if (b.kind == "gimbal")
        for (int k = 0; k < 2; ++k)
            if (!(b.frequency_hz[k] > 0.0) && !(b.stiffness[k] > 0.0))
                r.fail(nullptr, std::string(axis[k]) + "_frequency_hz",
                       "kind = \"gimbal\" needs a positive " + std::string(axis[k]) + "_frequency_hz or " + axis[k] + "_stiffness_nm_per_rad");
    r.finish();
}

void readStability(const toml::table& t, const std::string& file, StabilitySection& s) {
    TableReader r(t, "stability", file);
    s.dynamic_inflow = r.boolean("dynamic_inflow", false);
    s.hover_method = r.string("hover_method", std::string("auto"), {"auto", "multiblade", "floquet"});
    s.shaft_fixed_reference = r.boolean("shaft_fixed_reference", false);
    s.floquet_tolerance = r.number("floquet_tolerance", 1e-6, 0.0, 0.1, true, "relative exponent change at the step halving");
    s.floquet_integrator = r.string("floquet_integrator", std::string("magnus4"), {"magnus4", "rk4"});
    s.hover_start = r.string("hover_start", std::string("static"), {"static", "centrifugal"});
    // Dissimilar blades: one entry per blade (checked against the blade count by the command).
    s.blade_frequency_scale = numberArray(r, "blade_frequency_scale", 1, 0.1, 10.0, "per blade, times the tuned frequency", false);
    s.blade_damping_ratio = numberArray(r, "blade_damping_ratio", 1, 0.0, 1.0, "per blade, added structural damping ratio", false);
    if (const toml::node* n = r.get("mistuned_modes")) {
        const std::string accepted = "an array of mode labels (flap1, lag1, ...) of the rotating basis";
        const toml::array* a = n->as_array();
        if (!a) r.fail(n, "mistuned_modes", "expected " + accepted + ", got " + tomlTypeName(*n));
        for (const auto& item : *a) {
            if (!item.is_string()) r.fail(&item, "mistuned_modes", "expected a string; accepted: " + accepted);
            s.mistuned_modes.push_back(*item.value<std::string>());
        }
    }
    if (!s.mistuned_modes.empty() && s.blade_frequency_scale.empty() && s.blade_damping_ratio.empty())
        r.fail(r.get("mistuned_modes"), "mistuned_modes", "needs blade_frequency_scale or blade_damping_ratio");
    r.finish();
}

}  // namespace rotor3d
