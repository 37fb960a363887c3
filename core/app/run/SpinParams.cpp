#include "SpinParams.hpp"

namespace rubble
{
SpinParams SpinParams::fromConfig( const Config& c )
{
    SpinParams p;
    p.enabled = c.getBool( "spin.enabled" );
    p.table_file = c.getString( "spin.table_file" );
    p.period_start_h = c.getFloat( "spin.period_start_h" );
    p.period_inter_h = c.getFloat( "spin.period_inter_h" );
    p.period_final_h = c.getFloat( "spin.period_final_h" );
    p.time_start_s = c.getFloat( "spin.time_start_s" );
    p.time_inter_s = c.getFloat( "spin.time_inter_s" );
    p.time_final_s = c.getFloat( "spin.time_final_s" );
    p.rests = static_cast<int>( c.getInt( "spin.rests" ) );
    p.rest_s = c.getFloat( "spin.rest_s" );
    p.hold_from_s = c.getFloat( "spin.hold_from_s" );
    p.disruption_axis_drop = c.getFloat( "spin.disruption_axis_drop" );
    p.disruption_packing_drop = c.getFloat( "spin.disruption_packing_drop" );
    p.shed_distance_factor = c.getFloat( "spin.shed_distance_factor" );
    p.branch_period_min_h = c.getFloat( "spin.branch_period_min_h" );
    p.branch_period_max_h = c.getFloat( "spin.branch_period_max_h" );
    p.branch_step_h = c.getFloat( "spin.branch_step_h" );
    p.stop_after_disruption_s = c.getFloat( "spin.stop_after_disruption_s" );
    return p;
}
} // namespace rubble
