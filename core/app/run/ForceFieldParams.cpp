#include "ForceFieldParams.hpp"

namespace rubble
{
ForceFieldParams ForceFieldParams::fromConfig( const Config& c )
{
    ForceFieldParams p;
    GravityParams& g = p.gravity;
    g.method = c.getString( "gravity.method" );
    g.refresh_steps = static_cast<int>( c.getInt( "gravity.refresh_steps" ) );
    g.refresh_s = c.getFloat( "gravity.refresh_s" );
    g.theta = c.getFloat( "gravity.theta" );
    g.leaf_size = static_cast<int>( c.getInt( "gravity.leaf_size" ) );
    g.group_size = static_cast<int>( c.getInt( "gravity.group_size" ) );
    g.external_m_s2 = Vec3( c.getFloat( "gravity.external_x_m_s2" ), c.getFloat( "gravity.external_y_m_s2" ),
                            c.getFloat( "gravity.external_z_m_s2" ) );
    g.external_ramp_s = c.getFloat( "gravity.external_ramp_s" );

    ContactSettings& k = p.contact;
    k.enabled = c.getBool( "contact.enabled" );
    ContactMaterial& m = k.material;
    m.k_n = c.getFloat( "contact.k_n_N_m" );
    m.kt_over_kn = c.getFloat( "contact.kt_over_kn" );
    m.eps_n = c.getFloat( "contact.eps_n" );
    m.eps_t = c.getFloat( "contact.eps_t" );
    m.mu_s = c.getFloat( "contact.mu_s" );
    m.mu_t = c.getFloat( "contact.mu_t" );
    m.mu_r = c.getFloat( "contact.mu_r" );
    m.beta = c.getFloat( "contact.beta" );
    m.spring_frame_pair = c.getString( "contact.spring_frame" ) == "pair";
    k.skin_m = c.getFloat( "contact.skin_m" );
    k.rebuild_every_steps = static_cast<long>( c.getInt( "contact.rebuild_every_steps" ) );
    k.lanes = c.getBool( "contact.lanes" );
    k.force_sum = c.getString( "contact.force_sum" );
    k.rank_rebalance_imbalance = c.getFloat( "contact.rank_rebalance_imbalance" );
    k.rank_decomposition = c.getString( "contact.rank_decomposition" );
    k.stiffness_load = c.getString( "contact.stiffness_load" );
    k.load_factor = c.getFloat( "contact.load_factor" );
    k.overlap_target_fraction = c.getFloat( "contact.overlap_target_fraction" );
    k.steps_per_collision = c.getFloat( "contact.steps_per_collision" );
    k.calibrate_stiffness_at_s = c.getFloat( "contact.calibrate_stiffness_at_s" );
    k.overlap_warn_fraction = c.getFloat( "contact.overlap_warn_fraction" );
    k.overlap_stop_fraction = c.getFloat( "contact.overlap_stop_fraction" );

    WallsParams& w = p.walls;
    w.kind = c.getString( "walls.kind" );
    w.floor_z_m = c.getFloat( "walls.floor_z_m" );
    w.shell_radius_m = c.getFloat( "walls.shell_radius_m" );
    w.shake_amplitude_m = c.getFloat( "walls.shake_amplitude_m" );
    w.shake_frequency_hz = c.getFloat( "walls.shake_frequency_hz" );
    w.planes = c.getFloatRows( "walls.planes" );
    return p;
}
} // namespace rubble
