// The keys of the forces: self-gravity, the contact law, walls (read by ForceField).
#include "RunConfigSections.hpp"

#include "core/ConfigKeys.hpp"

namespace rubble
{
using namespace config_keys;

// [gravity]: self-gravity.
std::vector<ConfigKey> gravityConfigKeys()
{
    return { stringKey( "gravity.method", "tree",
                        "Self-gravity evaluation: 'tree' = linear octree with quadrupoles and a Barnes-Hut walk; "
                        "'direct' = O(N^2) summation (exact; small N and tests); 'none' = no self-gravity (e.g. a bed "
                        "under a uniform field).",
                        { "tree", "direct", "none" } ),
             floatKey( "gravity.theta", 0.5, "",
                       "Opening angle of the tree walk (rms relative force error ~6e-4 at 0.5, ~2.4e-3 at 0.7).", 0.0,
                       1.5, true ),
             intKey( "gravity.leaf_size", 16, "Particles per tree leaf (bucket).", 1, 4096 ),
             intKey( "gravity.group_size", 64,
                     "Particles per walk group of the tree (they share one traversal and its interaction lists; at "
                     "least gravity.leaf_size).",
                     1, 4096 ),
             intKey( "gravity.refresh_steps", 1,
                     "Evaluate self-gravity every this many steps and keep the accelerations in between (1 = every "
                     "step). Rubble piles are quasi-static: larger values trade accuracy for speed.",
                     1, 1e6 ),
             floatKey( "gravity.refresh_s", 0.0, "s",
                       "Evaluate self-gravity every this much simulated time instead of gravity.refresh_steps: "
                       "floor(refresh_s / dt) steps (at least 1) of the run's time step, so that the refresh does not "
                       "follow dt (a polydisperse pile's step is ~20x a monodisperse one's smaller). 0 = use "
                       "gravity.refresh_steps. The limits were the same with gravity kept for up to 20 s "
                       "(docs/performance.md, \"Gravity refresh\").",
                       0.0, inf ),
             floatKey( "gravity.external_x_m_s2", 0.0, "m/s^2", "Uniform external field, x component.", -1e308, 1e308 ),
             floatKey( "gravity.external_y_m_s2", 0.0, "m/s^2", "Uniform external field, y component.", -1e308, 1e308 ),
             floatKey( "gravity.external_z_m_s2", 0.0, "m/s^2",
                       "Uniform external field, z component (-9.80665 for the paper's 1 g shaking).", -1e308, 1e308 ),
             floatKey( "gravity.external_ramp_s", 0.0, "s",
                       "The uniform field grows linearly from 0 to its value over this time (0 = on at once): loads a "
                       "loose pile quasi-statically.",
                       0.0, inf ) };
}

// [contact]: the contact law (SPEC "Contact").
std::vector<ConfigKey> contactConfigKeys()
{
    return {
        boolKey( "contact.enabled", true, "Soft-sphere contacts between particles and with walls." ),
        floatKey( "contact.k_n_N_m", 0.0, "N/m",
                  "Normal spring constant k_N. 0 chooses it so that the largest overlap stays below "
                  "contact.overlap_target_fraction of the smallest radius (the choice and its reason are printed).",
                  0.0, inf ),
        stringKey( "contact.stiffness_load", "impact",
                   "Load the automatic k_N must carry: 'static' = central pressure of the settled body (spin-up "
                   "runs); 'impact' = also head-on impacts at the body's escape speed (collapse, shaking).",
                   { "static", "impact" } ),
        floatKey( "contact.load_factor", 1.0, "",
                  "Dynamic load factor on the static load of the automatic k_N (1 + Gamma for a container shaken "
                  "with peak acceleration Gamma g).",
                  1.0, 1e3 ),
        floatKey( "contact.overlap_target_fraction", 0.01, "",
                  "Largest overlap, as a fraction of the smallest radius, the automatic k_N aims at.", 0.0, 0.5, true ),
        floatKey(
            "contact.calibrate_stiffness_at_s", 0.0, "s",
            "Where k_N is automatic: at this time of the run, if the largest overlap since half that time "
            "exceeds contact.overlap_target_fraction of the smallest radius (the load estimate missed it), k_N is "
            "raised to meet the target (overlap ~ 1/k_N at a static load) and the automatic time step "
            "shortened with it; never lowered. 0 = never. The spin-up study bases set 3000 s, inside their "
            "4000 s of settling (docs/spinup.md, Convergence).",
            0.0, inf ),
        floatKey( "contact.steps_per_collision", 40.0, "",
                  "Automatic time step: the collision time pi sqrt(mu_min/k_N) divided by this.", 5.0, 1e6 ),
        floatKey( "contact.kt_over_kn", 2.0 / 7.0, "", "Tangential to normal stiffness k_S/k_N (paper: 2/7).", 0.0,
                  10.0 ),
        floatKey( "contact.eps_n", 0.55, "", "Normal coefficient of restitution.", 0.0, 1.0, true ),
        floatKey( "contact.eps_t", 0.55, "", "Tangential coefficient of restitution.", 0.0, 1.0, true ),
        floatKey( "contact.mu_s", 1.0, "", "Sliding friction coefficient mu_S.", 0.0, 100.0 ),
        floatKey( "contact.mu_t", 1.3, "", "Twisting friction coefficient mu_T (Eq. 12).", 0.0, 100.0 ),
        floatKey( "contact.mu_r", 1.05, "", "Rolling friction coefficient mu_R (Eq. 12).", 0.0, 100.0 ),
        floatKey( "contact.beta", 0.5, "", "Shape parameter beta (Eqs. 11-12).", 0.0, 10.0 ),
        stringKey( "contact.spring_frame", "pair",
                   "How the stored tangential and rolling springs follow the contact frame each step: 'pair' = "
                   "turned with the change of the normal and about the normal by the pair's mean spin (SPEC; "
                   "frame-indifferent: a rigidly spinning, stuck pile keeps its contact forces); 'normal' = only "
                   "projected onto the new tangent plane (the update before the fix; a spinning pile creeps).",
                   { "pair", "normal" } ),
        floatKey( "contact.rank_rebalance_imbalance", 1.05, "",
                  "Runs on several MPI ranks (docs/parallel.md): at a neighbour-list rebuild the contacts are "
                  "shared out anew when the busiest rank's cost exceeds the mean by this factor (1 = at every "
                  "rebuild). One rank: unused.",
                  1.0, 1e6 ),
        stringKey( "contact.rank_decomposition", "replicated",
                   "Runs on several MPI ranks (docs/parallel.md): 'replicated' = every rank holds every particle "
                   "and the ranks share out the force work; 'domain' = each rank holds only its own particles and a "
                   "halo of ghosts within the neighbour skin, particles migrate with their springs, self-gravity "
                   "from the gathered positions, output and analysis from the gathered model. Both give one "
                   "rank's files bit for bit, except that 'domain' with spin control adds the body's sums over "
                   "the ranks (round-off, not the same bits). One rank: unused.",
                   { "replicated", "domain" } ),
        floatKey( "contact.skin_m", 0.0, "m",
                  "Neighbour-list skin; the list is rebuilt when a particle has moved half of it (without walls: moved "
                  "other than with the pile's best-fit rigid motion, so a spinning pile keeps its list). 0 = 0.2 "
                  "r_min.",
                  0.0, inf ),
        intKey( "contact.rebuild_every_steps", 0,
                "Also rebuild the neighbour list every this many steps (0 = only when a particle has moved half the "
                "skin; cf. LAMMPS's neigh_modify every N check no). The trajectory does not depend on when the list "
                "is rebuilt (the same bits); for measuring a rebuild's cost and memory.",
                0, 1e9 ),
        boolKey( "contact.lanes", true,
                 "Evaluate the pair contacts in batches of vector lanes (16 contacts, AVX2 or wider) where the "
                 "build has them (RUBBLE_NATIVE, the default, on such a CPU); false = one contact at a time. The "
                 "same bits either way; for A/B timings (docs/performance.md)." ),
        stringKey( "contact.force_sum", "gather",
                   "How each particle's contact force is summed. 'gather' = per particle, its own pairs, then those "
                   "it is partner of in owner id order: the same bits for every thread count (and Serial). "
                   "'scatter' = the owners in 8 groups of even cost (chosen from the run's first list, kept in its "
                   "checkpoints), each adding its pairs' terms at once to its own "
                   "rows (one per owner and per outside partner), each particle's rows then summed in group order: "
                   "up to 1.3x faster on contact-bound beds of 20,000-100,000 spheres (docs/performance.md), "
                   "also the same bits for every thread count (but not the gather's: round-off apart); at most 8 "
                   "threads share its evaluation. 'scatter' needs a host backend and one MPI rank.",
                   { "gather", "scatter" } ),
        floatKey( "contact.overlap_warn_fraction", 0.01, "",
                  "Warn when the largest overlap exceeds this fraction of the smallest radius.", 0.0, 1.0, true ),
        floatKey( "contact.overlap_stop_fraction", 0.05, "",
                  "Stop with a checkpoint when the largest overlap exceeds this fraction of the smallest radius.", 0.0,
                  1.0, true ) };
}

// [walls]: plane walls and the shaken box.
std::vector<ConfigKey> wallsConfigKeys()
{
    return {
        stringKey( "walls.kind", "none",
                   "Rigid walls: 'none'; 'floor' = the plane z = walls.floor_z_m (particles above); 'shell' = the "
                   "inside of a sphere of walls.shell_radius_m about the origin, oscillating along z when "
                   "walls.shake_amplitude_m > 0; 'planes' = every plane of walls.planes (a walled box: a floor and "
                   "four sides, like LAMMPS's fix wall/gran or LIGGGHTS's primitive walls).",
                   { "none", "floor", "shell", "planes" } ),
        rowsKey( "walls.planes", 6, "m",
                 "Plane walls for walls.kind = 'planes', one row each: [x_m, y_m, z_m, n_x, n_y, n_z] = a point on "
                 "the plane (m) and its normal, pointing to the particles' side (any length but zero; normalised). "
                 "Each wall keeps its own contact history (index = row).",
                 -1e308, 1e308 ),
        floatKey( "walls.floor_z_m", 0.0, "m", "Height of the floor plane.", -1e308, 1e308 ),
        floatKey( "walls.shell_radius_m", 1000.0, "m", "Inner radius of the spherical shell.", 0.0, inf, true ),
        floatKey( "walls.shake_amplitude_m", 0.0, "m", "Amplitude of the shell's oscillation along z.", 0.0, inf ),
        floatKey( "walls.shake_frequency_hz", 0.0, "Hz", "Frequency of the shell's oscillation.", 0.0, inf ) };
}

} // namespace rubble
